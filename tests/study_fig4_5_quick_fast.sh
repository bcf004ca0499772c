#!/usr/bin/env bash
# The main job's study (studies/fig4_5_quick.toml) in fast mode: its points continue the grown piles
# shipped in studies/piles/ ([base] files), their records say so, and the summary sets the quick values
# beside the campaign's (fig4_5 in the repository's results/) and the thesis's. `magpile dem keep` writes
# a pile file and refuses to overwrite one; a study naming a missing pile file is refused before anything
# runs, naming the field and the file.
set -u
bin=$(realpath "$1"); src=$(realpath "$2")
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
passed=0; failed=0
ok() { if eval "$1"; then passed=$((passed+1)); else failed=$((failed+1)); echo "FAIL: $2"; fi; }
py=${MAGPILE_PYTHON:-/usr/bin/python3}

"$bin" study run "$src/studies/fig4_5_quick.toml" --fast --jobs 2 --no-plot --out "$work/q" --json > "$work/q.json" 2> "$work/q.err"
ok '[ $? -eq 0 ]' "study run --fast exited 0: $(tail -3 "$work/q.err")"
led="$work/q/fig4_5_quick-fast/ledger/fig4_5_quick"
ok '[ $(ls "$led" | wc -l) -eq 2 ]' "2 records (R = 0, 5; one realisation; no base pile grown)"
ok 'grep -q "\"base_run\": \"piles/fig4_5_base.r0.h5\"" "$led/magnet.R_5.r0.json"' "the record names the shipped pile it continued"
ok 'grep -q "\"seed\": 101" "$led/magnet.R_5.r0.json"' "realisation 0 has seed 101"
# the pile was continued, not grown: the first sample already holds the shipped pile's grains
n0=$("$py" -c "import h5py; print(int(h5py.File('$work/q/fig4_5_quick-fast/magnet.R_5.r0.h5')['/series/n_grains'][0]))")
npile=$("$py" -c "import h5py; print(h5py.File('$src/studies/piles/fig4_5_base.r0.h5')['/final/x'].shape[0])")
ok '[ "$n0" -ge "$npile" ]' "the run starts from the shipped pile ($n0 grains at the first sample, the pile has $npile)"
ok "$py -c \"
import json; j = json.load(open('$work/q.json'))
a = j['aggregate'] if 'aggregate' in j else j
rows = a['campaign_beside']['rows']
assert a['campaign_beside']['campaign'] == 'fig4_5'
r0 = [r for r in rows if r['quantity'] == 'alpha_r_deg at magnet.R = 0'][0]
assert r0['campaign'] is not None and r0['campaign_n'] >= 2, r0
assert r0['verdict'].split(' ')[0] in ('agrees', 'differs', 'inconclusive'), r0
assert r0['quick_n'] >= 2 or r0['verdict'].startswith('inconclusive'), r0  # no verdict from one realisation
\"" "the summary sets the campaign's ensemble (results/fig4_5) beside the quick values, with three-valued verdicts"
ok 'grep -q "this study - campaign" "$work/q/fig4_5_quick-fast/ensemble.md"' "ensemble.md holds the campaign table"

# dem keep: a pile file from a run; never over an existing file unless --force; only from a pile run
"$bin" dem keep "$work/q/fig4_5_quick-fast/magnet.R_0.r0.h5" -o "$work/kept.h5" --json > "$work/keep.json"
ok '[ $? -eq 0 ]' "dem keep exited 0"
ok "$py -c \"
import h5py; f = h5py.File('$work/kept.h5'); assert f.attrs['kind'] in (b'dem.pile', 'dem.pile'); assert '/final/x' in f and 'profile' not in f
\"" "the kept file is kind dem.pile with /final and no observables"
err=$("$bin" dem keep "$work/q/fig4_5_quick-fast/magnet.R_0.r0.h5" -o "$work/kept.h5" 2>&1 >/dev/null); rc=$?
ok '[ $rc -eq 2 ] && echo "$err" | grep -q "kept.h5"' "dem keep refuses to overwrite without --force (exit $rc: $err)"
err=$("$bin" dem keep "$work/q/fig4_5_quick-fast/summary.h5" -o "$work/k2.h5" 2>&1 >/dev/null); rc=$?
ok '[ $rc -eq 2 ] && echo "$err" | grep -q "not a DEM pile run" && [ ! -e "$work/k2.h5" ]' "dem keep refuses a file that is not a pile run (exit $rc: $err)"

# a study naming a missing pile file: refused before anything runs
mkdir -p "$work/s"
sed 's|files = \[.*\]|files = ["piles/nope.r0.h5", "piles/nope.r1.h5"]|' "$src/studies/fig4_5_quick.toml" > "$work/s/fig4_5_quick.toml"
err=$("$bin" study run "$work/s/fig4_5_quick.toml" --fast --no-plot --out "$work/bad" 2>&1 >/dev/null); rc=$?
ok '[ $rc -eq 2 ] && echo "$err" | grep -q "\[base\] files" && echo "$err" | grep -q "nope.r0.h5"' "a missing pile file is refused naming the field and file (exit $rc: $err)"
ok '[ ! -e "$work/bad" ]' "and no output folder is made"
echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
