#!/usr/bin/env bash
# The Python reader (python/magpile_reader) on small files of each kind written by the built binary: a DEM pile
# at R = 0 and R = 5, their paired comparison, a continuum slip file, a lattice sweep and integral, an alpha_r(R)
# line fit; tests/test_python_reader.py asserts what it reads. Then plot_paired.py draws the paired file with it.
# Usage: python_reader.sh MAGPILE PYTHON SOURCE_DIR
set -u
bin=$(realpath "$1")
py=$2
src=$(realpath "$3")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
produce() {  # produce FILE COMMAND...: write FILE with magpile COMMAND
  local out=$1; shift
  "$bin" "$@" > /dev/null 2> "$out.err" || { tail -5 "$out.err"; fail "magpile $* exited non-zero"; }
  [ -f "$out" ] || fail "magpile $* wrote no $out"
}
pile=(pile -q --set container.length=8e-3 --set insert.interval=600 --set time.duration=0.3
      --set observables.skip_left=1 --set observables.skip_right=1 --set observables.wait_for_outflow=false)
produce run0.h5 "${pile[@]}" --out run0.h5
produce run5.h5 "${pile[@]}" --set magnet.R=5 --out run5.h5
produce paired.h5 couple paired run0.h5 run5.h5 -o paired.h5
# Beside the comparison, the continuum's forecast calibrated at R = 0 (or why these runs allow none).
grep -q "^## The continuum's forecast, calibrated at R = 0" paired.md || fail "couple paired wrote no forecast section in paired.md"
"$bin" couple paired run0.h5 run5.h5 -o paired2.h5 --json > paired2.json || fail "couple paired --json exited non-zero"
"$py" -c "import json, sys; p = json.load(open('paired2.json'))['prediction']; sys.exit(0 if ('error' in p or 'calibration' in p) else 1)" \
  || fail "couple paired --json has no prediction (calibration or error)"
produce slip.h5 slip -q --set continuum.t_end=0.01 --out slip.h5
produce sweep.h5 lattice --geometry hexagon --rings-sweep 0,1,2,3 --heights 1,1.5,2 -o sweep.h5
produce rod.h5 lattice --geometry rod -o rod.h5
produce line.h5 fit-line --R 0,1,2 --alpha 20,21,22.5 --r-min 0 --write line.h5

"$py" "$src/tests/test_python_reader.py" "$src/python" "$work" || fail "test_python_reader.py"
"$py" "$src/studies/plot_paired.py" paired.h5 paired.png 2> plot.err || { tail -5 plot.err; fail "plot_paired.py exited non-zero"; }
[ -s paired.png ] || fail "plot_paired.py drew no figure"
# The slope drops beside the kinetic-energy events over alpha(t) of a pile (studies/plot_slope_drops.py).
"$bin" analyze run5.h5 --json > run5.json || fail "magpile analyze --json exited non-zero"
"$py" -c "import json, sys; s = json.load(open('run5.json'))['slope_drops']; sys.exit(0 if isinstance(s['drops'], list) and s['slope_drop_threshold_deg'] == 0.5 else 1)" \
  || fail "magpile analyze --json has no slope_drops with its drops and options"
"$py" "$src/studies/plot_slope_drops.py" drops.png --from 0 --to 0.3 run5.h5 run5.json 2> drops.err || { tail -5 drops.err; fail "plot_slope_drops.py exited non-zero"; }
[ -s drops.png ] || fail "plot_slope_drops.py drew no figure"
PYTHONPATH="$src/python" "$py" -m magpile_reader slip.h5 > list.txt || fail "python3 -m magpile_reader exited non-zero"
grep -q "^slip.h5: kind continuum.slip" list.txt && grep -q "/flow/v .*\[m s^-1\]" list.txt \
  || { head -5 list.txt; fail "python3 -m magpile_reader did not list the slip file"; }
echo "python_reader: all pass"
