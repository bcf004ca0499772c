#!/bin/bash
# The SIMD targets side by side, in one run of this script: a baseline build against a new build run on
# each target its dispatch offers (MAGPILE_SIMD, core/simd.hpp) and, if given, a portable build (configured
# with -DMAGPILE_NATIVE=OFF) on the same targets. Two measurements, on the same grown 2D pile:
#  * the dipole sum alone at fixed positions (bench/dipole_sum_bench: us per call, k = 1's whole sum and
#    the near and far parts of multiple time stepping), R = 5;
#  * whole steps of a continued R = 5 pile, k = 1 and MTS k = 20 (split 2.5 d, switch 1 d), DUR seconds,
#    each case REPS times with the binaries alternating, so that a drift of the machine's speed hits all.
# Prints minima and each one's speed relative to the baseline (> 1: faster than the baseline).
# Usage: bench/simd_compare.sh BASELINE_BUILD NEW_BUILD [PORTABLE_BUILD]
#        (env: INITIAL=<dem.run file> TARGETS="avx3 avx2 sse4" DUR=0.05 REPS=3 CALLS=300 THREADS=1)
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: bench/simd_compare.sh BASELINE_BUILD NEW_BUILD [PORTABLE_BUILD]" >&2; exit 2; }
INITIAL="${INITIAL:?set INITIAL to a grown 2D pile (a dem.run file)}"
TARGETS="${TARGETS:-avx3 avx2 sse4}" DUR="${DUR:-0.05}" REPS="${REPS:-3}" CALLS="${CALLS:-300}" THREADS="${THREADS:-1}"
[ -f "$INITIAL" ] || { echo "no $INITIAL" >&2; exit 2; }
# Each side: "label|build dir|MAGPILE_SIMD".
sides=("baseline|$1|")
for t in $TARGETS; do sides+=("new:$t|$2|$t"); done
if [ $# -ge 3 ]; then for t in $TARGETS; do sides+=("portable:$t|$3|$t"); done; fi
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
echo "# $(nproc) CPUs, load $(cut -d' ' -f1-3 /proc/loadavg); $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2-)"
echo "# $INITIAL; $THREADS thread(s); dipole sum $CALLS calls x 5 rounds; steps $DUR s x $REPS"
for r in $(seq "$REPS"); do
  for s in "${sides[@]}"; do
    IFS='|' read -r label dir simd <<<"$s"
    key=${label//:/_}
    if [ "$r" = 1 ]; then
      for part in all near far; do
        MAGPILE_SIMD="$simd" OMP_NUM_THREADS="$THREADS" "$dir/bench/dipole_sum_bench" "$INITIAL" --part "$part" \
          --reps "$CALLS" --set magnet.R=5 --set magnet.mts_split=2.5 --set magnet.mts_switch=1 > "$TMP/$key.sum_$part.json"
      done
    fi
    for k in 1 20; do
      MAGPILE_SIMD="$simd" OMP_NUM_THREADS="$THREADS" "$dir/magpile" dem run --initial "$INITIAL" --set magnet.R=5 \
        --set magnet.mts_every=$k --set magnet.mts_split=2.5 --set magnet.mts_switch=1 --set time.duration="$DUR" \
        -o "$TMP/run.h5" --json -q > "$TMP/$key.k$k.$r.json"
      rm -f "$TMP/run.h5"*
    done
  done
done
/usr/bin/python3 - "$TMP" "$REPS" "${sides[@]}" <<'PY'
import json, sys
tmp, reps, sides = sys.argv[1], int(sys.argv[2]), [s.split("|")[0] for s in sys.argv[3:]]
def load(p):
    return json.load(open(p))
rows = []
for label in sides:
    key = label.replace(":", "_")
    row = {"label": label}
    for part in ("all", "near", "far"):
        j = load(f"{tmp}/{key}.sum_{part}.json")
        row[part] = j["us_per_call"]
        row["target"] = j.get("simd_target", "(intrinsics)")
    for k in (1, 20):
        row[f"k{k}"] = min(load(f"{tmp}/{key}.k{k}.{r}.json")["ms_per_step"] for r in range(1, reps + 1))
    rows.append(row)
base = rows[0]
cols = [("all", "sum k=1 us"), ("near", "near us"), ("far", "far us"), ("k1", "step k=1 ms"), ("k20", "step k=20 ms")]
print(f"{'build:target':<18} {'dispatched':<13}" + "".join(f"{h:>22}" for _, h in cols))
for row in rows:
    cells = "".join(f"{row[c]:>12.4f} ({base[c] / row[c]:4.2f}x)" for c, _ in cols)
    print(f"{row['label']:<18} {row['target']:<13}" + cells)
print("(x: speed relative to the baseline, > 1 is faster)")
PY
