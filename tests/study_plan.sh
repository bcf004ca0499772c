#!/usr/bin/env bash
# `study run --plan`: runs nothing and writes nothing; says for every run whether it is complete or still to
# make; estimates a run's CPU time from the ledger's completed runs of its kind (studies/run_cost.hpp): with
# every record of the kind at one container length and duration, the estimate is the median of their CPU
# times (closed form), and a kind with no record has none.
set -u
bin=$(realpath "$1"); src=$(realpath "$2")
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
passed=0; failed=0
ok() { if eval "$1"; then passed=$((passed+1)); else failed=$((failed+1)); echo "FAIL: $2"; fi; }
study="$src/studies/fig4_5.toml"

"$bin" study run "$study" --fast --plan --out "$work/out" --json > "$work/plan0.json" 2> "$work/plan0.err"
ok '[ $? -eq 0 ]' "--plan on an empty ledger exits 0: $(cat "$work/plan0.err")"
ok '[ ! -e "$work/out" ]' "--plan wrote nothing (no output folder)"
"$MAGPILE_PYTHON" -c "
import json, sys
p = json.load(open('$work/plan0.json'))
assert p['plan'] and p['pending'] == len(p['runs']) == 12, (p['pending'], len(p['runs']))
assert all(r['status'] == 'to run' and r['estimated_cpu_s'] is None for r in p['runs']), 'an empty ledger estimates nothing'
assert p['unestimated'] == 12
"
ok '[ $? -eq 0 ]' "every run to make, none estimated"

"$bin" study run "$study" --fast --jobs 2 --no-plot --out "$work/out" --json > /dev/null 2> "$work/run.err"
ok '[ $? -eq 0 ]' "the fast study ran: $(tail -2 "$work/run.err")"
led="$work/out/fig4_5-fast/ledger"
"$bin" study run "$study" --fast --plan --out "$work/out" --json > "$work/plan1.json"
ok '[ "$("$MAGPILE_PYTHON" -c "import json; print(json.load(open(\"$work/plan1.json\"))[\"pending\"])")" = 0 ]' "nothing left to make after the run"

# One point's record and file gone: it is to make again, estimated from the other continued R > 0 runs.
cp -r "$led" "$work/ledger-before"
rm "$work/out/fig4_5-fast/magnet.R_5.r3.h5" "$led/fig4_5/magnet.R_5.r3.json"
"$bin" study run "$study" --fast --plan --out "$work/out" --json > "$work/plan2.json"
ok '[ $? -eq 0 ]' "--plan after removing one run"
"$MAGPILE_PYTHON" - "$work/plan2.json" "$led/fig4_5" <<'PY'
import glob, json, statistics, sys
p = json.load(open(sys.argv[1]))
todo = [r for r in p["runs"] if r["status"] == "to run"]
assert [r["run"] for r in todo] == ["magnet.R_5.r3"], todo
recs = [json.load(open(f)) for f in glob.glob(sys.argv[2] + "/magnet.R_5.*.json")]
expected = statistics.median(r["cost"]["cpu_s"] for r in recs)
got = todo[0]["estimated_cpu_s"]
assert todo[0]["estimate_basis"] == len(recs) == 3, (todo[0]["estimate_basis"], len(recs))
assert abs(got - expected) <= 1e-9 * expected, (got, expected)
print("estimate", got, "= median of", len(recs), "records")
PY
ok '[ $? -eq 0 ]' "the estimate is the median CPU time of the kind's records"
ok 'diff -r "$work/ledger-before" "$led" | grep -v "magnet.R_5.r3" | grep -q . ; [ $? -ne 0 ]' "--plan left the ledger as it was"
echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
