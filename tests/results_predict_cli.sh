#!/usr/bin/env bash
# `magpile results predict` on the repository's ledger: the report (markdown and --json with the
# calibration, the points and the ablation), the JSON file and the figure it writes, and the refusal to
# overwrite either; a 3D study's report per width and wall friction. The physics of the prediction is tested
# in tests/test_continuum_creep.cpp.
set -u
bin=$(realpath "$1")
repo=$(realpath "$2")
py=${MAGPILE_PYTHON:-/usr/bin/python3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
led=(--ledger "$repo/results" --studies "$repo/studies")
fail() { echo "FAIL: $*"; exit 1; }

"$bin" results predict fig4_5 "${led[@]}" > report.md 2> err.txt || fail "predict: $(cat err.txt)"
grep -q "Calibration at R = 0" report.md || fail "no calibration line in the report"
grep -q "^| static Mohr-Coulomb column" report.md || fail "no ablation table in the report"

"$bin" results predict fig4_5 "${led[@]}" --zero-field feed_r0 --json -o report.json --figure pred.png > stdout.json 2> err.txt ||
  fail "predict --json -o --figure: $(cat err.txt)"
# stdout carries the report plus what every --json adds (the SIMD target): the file's keys all agree with it.
"$py" -c 'import json,sys; o=json.load(open(sys.argv[1])); f=json.load(open(sys.argv[2])); sys.exit(any(o.get(k) != v for k, v in f.items()))' \
  stdout.json report.json || fail "the -o file differs from --json's stdout"
"$py" - report.json <<'PY' || fail "report content"
import json, sys
r = json.load(open(sys.argv[1]))
cal = r["calibration"]
assert cal["mu_s"] > 0 and cal["points"] >= 4, cal
assert len(cal["conditions"]) >= 2, "the feed_r0 zero-field conditions are listed"
Rs = [p["R"] for p in r["points"]]
assert Rs == sorted(Rs) and Rs[0] == 0 and Rs[-1] > 0, Rs
for p in r["points"]:
    assert p["lambda_verdict"] in ("agrees", "differs", "inconclusive", "no data"), p
assert r["dalpha_dR"]["verdict"] in ("agrees", "differs", "inconclusive", "no data")
names = [row["name"] for row in r["ablation"]]
assert names[0] == "prediction" and "static Mohr-Coulomb column" in names, names
PY
[ "$(head -c 8 pred.png | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "pred.png is not a PNG"

# A 3D study sweeps the width and mu_w as well: one calibrated R sweep per group, each with its dip, and the
# wall rows in the ablation of a group whose walls have friction; the figure has a row per group.
"$bin" results predict dip3d "${led[@]}" --json -o dip.json --figure dip.png > /dev/null 2> err.txt ||
  fail "predict dip3d: $(cat err.txt)"
"$py" - dip.json <<'PY' || fail "grouped report content"
import json, sys
r = json.load(open(sys.argv[1]))
groups = r["groups"]
assert groups and all(g["group"].startswith("container.width = ") for g in groups), [g["group"] for g in groups]
done = [g for g in groups if "points" in g]
assert done, "at least one group is predicted"
for g in done:
    assert g["dip"]["verdict"] in ("agrees", "differs", "inconclusive", "no data"), g["dip"]
    names = [row["name"] for row in g["ablation"]]
    if "walls.mu = 0.5" in g["group"]:
        assert g["calibration"]["side_walls"] and "no side walls" in names and "walls without the pull" in names, names
for g in groups:
    assert "points" in g or g["error"], g
PY
[ "$(head -c 8 dip.png | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "dip.png is not a PNG"

# Neither output is overwritten: exit 2, the files as they were.
before=$(md5sum report.json pred.png)
"$bin" results predict fig4_5 "${led[@]}" -o report.json > /dev/null 2> err.txt; rc=$?
[ "$rc" -eq 2 ] && grep -q "exists" err.txt || fail "-o onto an existing file: rc=$rc $(cat err.txt)"
"$bin" results predict fig4_5 "${led[@]}" --figure pred.png > /dev/null 2> err.txt; rc=$?
[ "$rc" -eq 2 ] && grep -q "exists" err.txt || fail "--figure onto an existing file: rc=$rc $(cat err.txt)"
[ "$before" = "$(md5sum report.json pred.png)" ] || fail "an existing output was changed"

# `results avalanches`: the fed column against the DEM's avalanches, per box length of fig4_15_16.
"$bin" results avalanches fig4_15_16 "${led[@]}" --json > aval.json 2> err.txt || fail "avalanches: $(cat err.txt)"
"$py" - aval.json <<'PY' || fail "avalanche report content"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["study"] == "fig4_15_16" and r["groups"], r
for g in r["groups"]:
    if "error" in g:
        continue
    assert 0 < g["mu_s"] < g["mu_start"], g
    for row in g["rows"]:
        assert row["rate_verdict"] in ("agrees", "differs", "inconclusive", "no data"), row
        assert row["feed_rate_m_s"] > 0 and row["column"]["cycles"] >= 0, row
PY
"$bin" results avalanches fig4_15_16 "${led[@]}" --figure aval.png > /dev/null 2> err.txt || fail "avalanches --figure: $(cat err.txt)"
[ "$(head -c 8 aval.png | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "aval.png is not a PNG"
"$bin" results avalanches fig4_15_16 "${led[@]}" --figure aval.png > /dev/null 2> err.txt; rc=$?
[ "$rc" -eq 2 ] && grep -q "exists" err.txt || fail "avalanches --figure onto an existing file: rc=$rc $(cat err.txt)"
"$bin" results avalanches fig4_5 "${led[@]}" > /dev/null 2> err.txt; rc=$?
[ "$rc" -eq 2 ] && grep -q "no record of study fig4_5 has avalanche statistics" err.txt || fail "avalanches without statistics: rc=$rc $(cat err.txt)"
"$bin" results avalanches fig4_15_16 "${led[@]}" --t-end 1 --t-skip 2 > /dev/null 2> err.txt; rc=$?
[ "$rc" -eq 2 ] && grep -q "\-\-t-skip 2 s must be below \-\-t-end 1 s" err.txt || fail "--t-skip past --t-end: rc=$rc $(cat err.txt)"
"$bin" results avalanches dip3d "${led[@]}" > /dev/null 2> err.txt; rc=$?
[ "$rc" -eq 2 ] && grep -q "is a 3D pile" err.txt || fail "avalanches of a 3D study: rc=$rc $(cat err.txt)"
echo "results predict and avalanches: report, JSON, figure and refusals as specified"
