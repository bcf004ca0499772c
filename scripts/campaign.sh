#!/usr/bin/env bash
# The results campaign, resumable across sessions and machines (docs/results.md).
#   bash scripts/campaign.sh start [build-dir]   start it in the background (a frozen copy of the binary and
#                                                 the study files, so rebuilding does not disturb it; JOBS=2,
#                                                 LANES=1: study commands side by side, STUDIES: the list)
#   bash scripts/campaign.sh status               what runs now, how far each run is, records so far
#   bash scripts/campaign.sh commit               regenerate docs/results.md and its figures, commit the records (safe
#                                                 while the campaign runs: what lands meanwhile waits for the next)
#   bash scripts/campaign.sh stop                 stop it (its runs write checkpoints; start resumes them)
#   bash scripts/campaign.sh carry                after stop: commit the checkpoints of the runs still in flight
#                                                 (campaign/checkpoints/) and the final configurations of the base
#                                                 piles that points still to run continue (campaign/bases/), so
#                                                 that start on another machine resumes them instead of starting
#                                                 over
# Runs and checkpoints live in $CAMPAIGN (default /work/campaign, outside the work tree); every completed run's
# record goes straight into the repository's results/, which is what survives: commit it as it grows. A run
# longer than a machine's lease (a W = 10 d 3D pile, an L = 100 d 2D one) goes on across machines through its
# carried checkpoint; its record names every build that stepped it (provenance.segments).
# The order: fig4_5's validation points (R = 0, 5, 10), the thesis's protocol (protocol_check), the rest of
# fig4_5, then the other §4.2 figures (STUDIES overrides the list after the first two; an entry
# study:key=v1,v2 runs only those points first, e.g. STUDIES="fig4_5 fig4_6_9:contact.normal=hertz,linear fig4_6_9";
# several filters join with +: fig4_24_26:container.width=2.4e-3+magnet.R=0,1.5).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
camp=${CAMPAIGN:-/work/campaign}
jobs=${JOBS:-2}
cmd=${1:-status}

start() {
  local build=${1:-$repo/build}
  [ -x "$build/magpile" ] || { echo "no magpile in $build: build it first" >&2; exit 2; }
  # Every record names the commit its binary was built from: the tree committed, and the binary rebuilt
  # from it (the build reads the commit at every build), so that no record says "dirty".
  if [ -n "$(git -C "$repo" status --porcelain --untracked-files=no)" ]; then
    echo "uncommitted changes in $repo: commit them first (the campaign's records name the commit they ran)" >&2
    exit 2
  fi
  cmake --build "$build" --target magpile > /dev/null || { echo "rebuilding $build failed" >&2; exit 2; }
  if pgrep -f "$camp/bin/" > /dev/null; then echo "the campaign is already running (bash $0 status)" >&2; exit 2; fi
  local c
  c=$(git -C "$repo" rev-parse --short HEAD)
  mkdir -p "$camp/bin" "$camp/out"
  restore_carried
  cp "$build/magpile" "$camp/bin/magpile-$c"
  rm -rf "$camp/studies-$c" && cp -r "$repo/studies" "$camp/studies-$c"
  local rest=${STUDIES:-"fig4_5 mu0_angle fig4_6_9 fig4_15_16 fig4_18_21 horizontal_field:container.width=2.4e-3 dip3d:container.width=2.4e-3 horizontal_field dip3d"}
  # LANES=n runs n study commands side by side, each with JOBS/n jobs, so that no core idles while one
  # study waits for its last run. Every entry of one study goes to the same lane (two runners may not share a
  # study's output folder), the studies dealt out in the order they first appear. Studies that share runs
  # ([study] reuse) should share a lane too: a run one lane is making, the other would make again.
  local lanes=${LANES:-1} lane_jobs
  lane_jobs=$(( jobs / lanes )); [ "$lane_jobs" -ge 1 ] || lane_jobs=1
  local -a lane_list=() names=()
  local e s k i
  for e in $rest; do
    s=${e%%:*}; k=-1
    for i in "${!names[@]}"; do [ "${names[$i]}" = "$s" ] && k=$i; done
    if [ "$k" -lt 0 ]; then names+=("$s"); k=$(( ${#names[@]} - 1 )); fi
    lane_list[$(( k % lanes ))]+="$e "
  done
  rm -f "$camp"/run*.sh
  for (( i = 0; i < lanes; i++ )); do
    {
      cat <<HEAD
#!/usr/bin/env bash
cd "$camp"
B=$camp/bin/magpile-$c
S=$camp/studies-$c
L=$repo/results
HEAD
      # The validation points and the thesis's protocol first, in the first lane.
      [ "$i" -eq 0 ] && cat <<FIRST
\$B study run \$S/fig4_5.toml --jobs $lane_jobs --out out --ledger \$L --only magnet.R=0,5,10 --no-plot --json > log-fig4_5-first.json 2> log-fig4_5-first.err
\$B study run \$S/protocol_check.toml --jobs $lane_jobs --out out --ledger \$L --no-plot --json > log-protocol_check.json 2> log-protocol_check.err
FIRST
      cat <<LOOP
for e in ${lane_list[$i]:-}; do
  s=\${e%%:*}; only=(); log=\$s
  if [ "\$e" != "\$s" ]; then
    for f in \$(echo "\${e#*:}" | tr '+' ' '); do only+=(--only "\$f"); done
    log=\$s-\$(echo "\${e#*:}" | tr -c 'A-Za-z0-9._\n-' '_')
  fi
  \$B study run \$S/\$s.toml --jobs $lane_jobs --out out --ledger \$L "\${only[@]}" --no-plot --json > log-\$log.json 2> log-\$log.err
done
LOOP
    } > "$camp/run-$i.sh"
    chmod +x "$camp/run-$i.sh"
    (cd "$camp" && setsid nohup "$camp/run-$i.sh" > /dev/null 2>&1 &)
  done
  echo "campaign started with magpile-$c ($lanes lane(s) of $lane_jobs job(s)); logs in $camp"
}

status() {
  local active
  active=$(pgrep -af "$camp/bin/.* dem (run|bed)" | grep -o "output [^ ]*" | sed 's/output //' || true)
  [ -n "$active" ] || echo "no run active"
  for f in $active; do
    printf '%s: %s\n' "$f" "$(tail -c 200 "$camp/${f%.h5}.log" 2>/dev/null | tr '\r' '\n' | grep 'dem: step' | tail -1)"
  done
  for d in "$repo"/results/*/; do [ -d "$d" ] && echo "$(basename "$d"): $(ls "$d" | wc -l) records"; done
  return 0
}

commit() {
  local bin=$repo/build/magpile
  # The docs are generated from a copy of the ledger taken now, and exactly that copy's records are committed:
  # a record the campaign appends meanwhile waits for the next commit instead of leaving docs/results.md out of
  # step with the committed ledger (records are renamed into place whole, so the copy holds whole records).
  local snap
  snap=$(mktemp -d)
  trap 'rm -rf "$snap"' RETURN
  cp -a "$repo/results/." "$snap/"
  mkdir -p "$repo/docs/figures/results"
  for s in fig4_5 fig4_6_9 fig4_10_12 fig4_13 fig4_15_16 fig4_18_21 fig4_22_23 dip3d horizontal_field mts3d_check; do
    "$bin" results plot $s --ledger "$snap" --studies "$repo/studies" -o "$repo/docs/figures/results/$s.png" > /dev/null 2>&1 || {
      echo "no figure of $s (no records yet?)"
      git -C "$repo" rm -q --cached --ignore-unmatch "docs/figures/results/$s.png"
      rm -f "$repo/docs/figures/results/$s.png"
    }
  done
  # The dip's contrasts (each base pile's two runs joined), beside dip3d's grouped figure.
  "$bin" results plot dip3d --script plot_contrasts.py --ledger "$snap" --studies "$repo/studies" \
    -o "$repo/docs/figures/results/dip3d_contrasts.png" > /dev/null 2>&1 || rm -f "$repo/docs/figures/results/dip3d_contrasts.png"
  # The 3D piles' profiles across the width and up the central strip (Figs 4.31-4.36), from dip3d's records.
  "$bin" results plot dip3d --script plot_profiles3d.py --ledger "$snap" --studies "$repo/studies" \
    -o "$repo/docs/figures/results/dip3d_profiles.png" > /dev/null 2>&1 || {
    git -C "$repo" rm -q --cached --ignore-unmatch docs/figures/results/dip3d_profiles.png
    rm -f "$repo/docs/figures/results/dip3d_profiles.png"
  }
  rm -f "$repo/docs/figures/results/predict_fig4_5.png" "$repo/docs/figures/results/predict_dip3d.png"
  "$bin" results predict fig4_5 --zero-field feed_r0 --ledger "$snap" --studies "$repo/studies" \
    --figure "$repo/docs/figures/results/predict_fig4_5.png" > /dev/null
  "$bin" results predict dip3d --ledger "$snap" --studies "$repo/studies" \
    --figure "$repo/docs/figures/results/predict_dip3d.png" > /dev/null || echo "no continuum figure of dip3d"
  rm -f "$repo/docs/figures/results/avalanches_fig4_15_16.png"
  "$bin" results avalanches fig4_15_16 --ledger "$snap" --studies "$repo/studies" \
    --figure "$repo/docs/figures/results/avalanches_fig4_15_16.png" > /dev/null || echo "no avalanche figure of fig4_15_16"
  # The page last: it shows a figure only where one was drawn.
  "$bin" results docs --template "$repo/docs/results.md.in" --ledger "$snap" --studies "$repo/studies" > /dev/null
  (cd "$snap" && find . -type f -name '*.json' -printf 'results/%P\0') | git -C "$repo" add --pathspec-from-file=- --pathspec-file-nul
  git -C "$repo" add docs/results.md docs/figures/results
  if git -C "$repo" diff --cached --quiet; then echo "nothing new"; return; fi
  git -C "$repo" commit -q -m "results: campaign records so far; docs/results.md and its figure regenerated" && echo committed
}

carried=$repo/campaign/checkpoints
bases=$repo/campaign/bases

# The carried checkpoints into the campaign's folders, where the study runner finds and resumes them; one
# already there (this machine's own, as new or newer) is kept.
restore_carried() {
  local f rel n=0
  [ -d "$carried" ] || return 0
  while IFS= read -r -d '' f; do
    rel=${f#"$carried"/}; rel=${rel%.xz}
    [ -e "$camp/out/$rel" ] && continue
    mkdir -p "$(dirname "$camp/out/$rel")" && xz -dc "$f" > "$camp/out/$rel.tmp" && mv "$camp/out/$rel.tmp" "$camp/out/$rel" && n=$((n + 1))
  done < <(find "$carried" -name '*.h5.ckpt.h5.xz' -print0)
  [ "$n" -eq 0 ] || echo "resuming $n carried checkpoint(s) from campaign/checkpoints"
  n=0
  [ -d "$bases" ] || return 0
  while IFS= read -r -d '' f; do
    rel=${f#"$bases"/}
    [ -e "$camp/out/$rel" ] && continue
    mkdir -p "$(dirname "$camp/out/$rel")" && cp "$f" "$camp/out/$rel" && n=$((n + 1))
  done < <(find "$bases" -name '*.h5' -print0)
  [ "$n" -eq 0 ] || echo "continuing from $n carried base pile(s) from campaign/bases"
}

# The base piles of study $1 that a point still to run continues (its plan, against the repository's ledger);
# fails (exit 1, nothing printed) when the plan cannot be made, so that nothing carried is dropped on its word.
bases_wanted() {
  local plan
  plan=$("$repo/build/magpile" study run "$repo/studies/$1.toml" --plan --out "$camp/out" --ledger "$repo/results" --json 2> /dev/null) ||
    return 1
  /usr/bin/python3 -c '
import json, sys
plan = json.load(sys.stdin)
print("\n".join(sorted({r["base_run"] for r in plan["runs"] if "base_run" in r and r["status"] == "to run"})))' <<< "$plan"
}

# A base pile's final configuration, its parameters and provenance (all that a point continuing it reads:
# dem run --initial takes /final), ~1 % of its run file.
strip_base() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import sys, h5py
src, dst = sys.argv[1:3]
with h5py.File(src, "r") as a, h5py.File(dst + ".tmp", "w") as b:
    for k, v in a.attrs.items():
        b.attrs[k] = v
    b.attrs["carried"] = "the base pile's /final and /parameters only (scripts/campaign.sh carry); its record is in the ledger"
    for g in ("parameters", "final"):
        a.copy(g, b)
import os
os.replace(dst + ".tmp", dst)
PY
}

# The CPU seconds a checkpoint's run has cost so far (its /state@cpu_s).
checkpoint_cpu_s() {
  /usr/bin/python3 -c 'import sys, h5py; print(int(h5py.File(sys.argv[1], "r")["/state"].attrs.get("cpu_s", 0)))' "$1"
}

# The checkpoints of the runs not yet in the ledger into campaign/checkpoints/<study>/ (xz: the observer's
# series are most of a checkpoint and grow with the run, ~1 MB per 10 s of a 2D pile), committed; a carried
# one whose run has since made its record is removed. Only runs that have cost CARRY_MIN_CPU_S (default
# 1800 s) are carried: a shorter one is cheaper to run again than to keep in the history. Only while nothing
# runs: a stopped run's checkpoint is its last state, a running one's may be minutes old.
carry() {
  if pgrep -f "$camp/bin/" > /dev/null; then echo "the campaign is running: bash $0 stop first" >&2; exit 2; fi
  local f s id n=0 cpu
  while IFS= read -r -d '' f; do
    s=$(basename "$(dirname "$f")"); id=$(basename "$f" .h5.ckpt.h5)
    [ -e "$repo/results/$s/$id.json" ] || [ -e "$camp/out/$s/$id.h5" ] && continue
    cpu=$(checkpoint_cpu_s "$f")
    if [ "$cpu" -lt "${CARRY_MIN_CPU_S:-1800}" ]; then echo "not carried ($cpu s of CPU so far): $s/$id"; continue; fi
    mkdir -p "$carried/$s" && xz -6 -T1 -c "$f" > "$carried/$s/$id.h5.ckpt.h5.xz" && n=$((n + 1))
    echo "carried ($cpu s of CPU so far, $(du -k "$carried/$s/$id.h5.ckpt.h5.xz" | cut -f1) KiB): $s/$id"
  done < <(find "$camp/out" -name '*.h5.ckpt.h5' -print0 2>/dev/null)
  # The base piles that points still to run continue; carried ones no point needs any more go.
  local want nb=0
  for s in $( (ls "$camp/out" "$bases" 2> /dev/null || true) | grep -v ':$' | sort -u); do
    [ -f "$repo/studies/$s.toml" ] || continue
    if ! want=$(bases_wanted "$s"); then echo "no plan of $s: its carried base piles are kept" >&2; continue; fi
    for f in "$bases/$s"/*.h5; do
      [ -f "$f" ] || continue
      id=$(basename "$f" .h5)
      grep -qxF "$id" <<< "$want" || { git -C "$repo" rm -q --cached --ignore-unmatch "${f#"$repo"/}"; rm -f "$f"; }
    done
    for id in $want; do
      [ -f "$camp/out/$s/$id.h5" ] && [ -f "$repo/results/$s/$id.json" ] && [ ! -f "$bases/$s/$id.h5" ] || continue
      mkdir -p "$bases/$s" && strip_base "$camp/out/$s/$id.h5" "$bases/$s/$id.h5" && nb=$((nb + 1))
    done
  done
  [ -d "$bases" ] && git -C "$repo" add -A campaign/bases
  echo "$nb base pile(s) carried"
  if [ -d "$carried" ]; then
    while IFS= read -r -d '' f; do
      s=$(basename "$(dirname "$f")"); id=$(basename "$f" .h5.ckpt.h5.xz)
      [ -e "$repo/results/$s/$id.json" ] && { git -C "$repo" rm -q --cached --ignore-unmatch "${f#"$repo"/}"; rm -f "$f"; }
    done < <(find "$carried" -name '*.h5.ckpt.h5.xz' -print0)
    git -C "$repo" add -A campaign/checkpoints
  fi
  echo "$n checkpoint(s) of runs in flight carried"
  if git -C "$repo" diff --cached --quiet; then echo "nothing new"; return; fi
  git -C "$repo" commit -q -m "campaign: checkpoints of the runs in flight, carried to the next machine" && echo committed
}

stop() {
  pkill -f "$camp/run(-[0-9]+)?[.]sh" || true
  pkill -TERM -f "$camp/bin/.* study run" || true
  echo "stopped; its runs wrote checkpoints (bash $0 start resumes them)"
}

case $cmd in
  start) start "${2:-}" ;;
  status) status ;;
  commit) commit ;;
  stop) stop ;;
  carry) carry ;;
  *) echo "usage: bash $0 start [build-dir] | status | commit | stop | carry" >&2; exit 2 ;;
esac
