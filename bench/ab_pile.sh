#!/bin/bash
# Two magpile binaries on the thesis's own pile, in one run of this script: each continues
# the same grown 2D pile (default: the full-length R = 5 run of studies/fig4_5.toml) for DUR seconds
# at R = 5 with multiple time stepping (k = 20, split 2.5 d, switch 1 d), the two alternating REPS
# times so that a drift of the shared machine's speed hits both alike. Prints each binary's minimum
# and median ms/step and the ratio of the minima.
# Usage: bench/ab_pile.sh OLD_MAGPILE NEW_MAGPILE
#        (env: INITIAL=out/studies/fig4_5/magnet.R_5.h5 DUR=0.1 REPS=4 THREADS=1 EXTRA="--set ...")
# To build the old binary: git worktree add /tmp/old <commit> && cmake -S /tmp/old -B /tmp/old/build
#   -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/old/build -j2 --target magpile
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
[ $# -eq 2 ] || { echo "usage: bench/ab_pile.sh OLD_MAGPILE NEW_MAGPILE" >&2; exit 2; }
INITIAL="${INITIAL:-$ROOT/out/studies/fig4_5/magnet.R_5.h5}"
DUR="${DUR:-0.1}" REPS="${REPS:-4}" THREADS="${THREADS:-1}" EXTRA="${EXTRA:-}"
[ -f "$INITIAL" ] || { echo "no $INITIAL: run studies/fig4_5.toml, or set INITIAL to a dem.run file" >&2; exit 2; }
for exe in "$1" "$2"; do [ -x "$exe" ] || { echo "not an executable: $exe" >&2; exit 2; }; done
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
echo "# $(date -u +%FT%TZ) $(nproc) CPUs, load $(cut -d' ' -f1-3 /proc/loadavg); $INITIAL, $DUR s, $THREADS thread(s)"
for r in $(seq "$REPS"); do
  for side in old new; do
    exe="$1"; [ "$side" = new ] && exe="$2"
    # shellcheck disable=SC2086
    OMP_NUM_THREADS="$THREADS" "$exe" dem run --initial "$INITIAL" --set magnet.R=5 --set magnet.mts_every=20 \
      --set magnet.mts_split=2.5 --set magnet.mts_switch=1 --set time.duration="$DUR" $EXTRA \
      -o "$TMP/$side.h5" --json -q > "$TMP/$side.$r.json"
    rm -f "$TMP/$side.h5"*
  done
done
/usr/bin/python3 - "$TMP" "$REPS" "$1" "$2" <<'PY'
import json, statistics, sys
tmp, reps, names = sys.argv[1], int(sys.argv[2]), {"old": sys.argv[3], "new": sys.argv[4]}
mins = {}
for side in ("old", "new"):
    v = [json.load(open(f"{tmp}/{side}.{r}.json"))["ms_per_step"] for r in range(1, reps + 1)]
    mins[side] = min(v)
    print(f"{side} {names[side]}: ms/step min {min(v):.4f} median {statistics.median(v):.4f} (n {len(v)})")
print(f"new is {mins['old'] / mins['new']:.2f}x the speed of old (ratio of the minima)")
PY
