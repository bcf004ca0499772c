#!/usr/bin/env bash
# The quick paired study in fast mode, end to end (runner, resume, aggregation, coupling, figures),
# and the regression test of its decay lengths and angles against tests/reference/quick_paired_fast.json
# (regenerate with: bash scripts/regenerate-references.sh).
set -u
bin=$(realpath "$1"); src=$(realpath "$2")
py=/usr/bin/python3
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
"$bin" study run "$src/studies/quick_paired.toml" --fast --jobs 2 --out "$work" --json > "$work/first.json" 2> "$work/first.err" \
  || { echo "FAIL: study run exited $?"; tail -20 "$work/first.err"; exit 1; }
"$bin" study run "$src/studies/quick_paired.toml" --fast --jobs 2 --out "$work" --json > "$work/second.json" 2>/dev/null \
  || { echo "FAIL: resumed study run exited $?"; exit 1; }
"$bin" analyze "$work/quick_paired-fast/magnet.R_5.h5" --json > "$work/analyze.json" || { echo "FAIL: analyze exited $?"; exit 1; }
"$py" - "$work" "$src/tests/reference/quick_paired_fast.json" <<'PY'
import json, math, os, sys
work, refpath = sys.argv[1], sys.argv[2]
first = json.load(open(os.path.join(work, "first.json")))
second = json.load(open(os.path.join(work, "second.json")))
passed = failed = 0
def check(cond, what):
    global passed, failed
    if cond: passed += 1
    else:
        failed += 1; print("FAIL:", what)
check(first["ran"] == 3 and not first["failed"], f"three runs ran: {first['ran']} {first['failed']}")
check(second["ran"] == 0 and second["skipped_complete"] == 3, "a second invocation resumes: skips the 3 complete runs")
d = os.path.join(work, "quick_paired-fast")
for f in ["summary.h5", "summary.csv", "summary.md", "paired.h5", "paired.md", "paired.csv"]:
    check(os.path.exists(os.path.join(d, f)), f"{f} written")
try:
    import matplotlib  # noqa: F401
    check(os.path.exists(os.path.join(d, "quick_paired.png")) and os.path.exists(os.path.join(d, "quick_paired_paired.png")), "figures")
except ImportError:
    pass
pts = {p["R"]: p for p in first["paired"]["points"]}
cal = first["paired"]["calibration"]
# Physics: the calibrated continuum reproduces alpha_r(0) exactly (mu = tan alpha_r(0), no walls);
# magnetic cohesion is load-independent, so the continuum column fails at its base (first failure
# at depth H), and deeper as the pile grows with R; the DEM's zero-field angle lies in the range of
# frictional discs, and its motion reaches deeper with cohesion (lambda grows, §4.2.7).
check(abs(pts[0]["cont_alpha_deg"] - pts[0]["dem_alpha_deg"]) < 1e-6, "continuum alpha_max(0) = DEM alpha_r(0) after calibration")
check(abs(math.tan(math.radians(pts[0]["dem_alpha_deg"])) - cal["mu"]) < 1e-9, "mu = tan alpha_r(0)")
check(12 < pts[0]["dem_alpha_deg"] < 30, f"alpha_r(0) = {pts[0]['dem_alpha_deg']} in the range of frictional discs")
for R in (2, 5):
    check(abs(pts[R]["cont_failure_depth_static_d"] - pts[R]["H_m"] / 0.8e-3) < 0.05, f"R={R}: continuum fails at the base")
    check(pts[R]["cont_alpha_deg"] > pts[0]["cont_alpha_deg"], f"R={R}: cohesion raises alpha_max")
check(pts[5]["dem_lambda_d"] > pts[0]["dem_lambda_d"], "DEM decay length grows with R")
check(0.2 < cal["kappa"] < 1.0, f"kappa = |F_net|/F_v = {cal['kappa']} is partial cancellation")
# `magpile analyze` reads the same run as the coupling layer and fits it the same way.
an = json.load(open(os.path.join(work, "analyze.json")))
check(abs(an["alpha_r_deg"] - pts[5]["dem_alpha_deg"]) < 1e-12, "analyze: alpha_r as the paired table")
check(abs(an["lambda_exp_d"] - pts[5]["dem_lambda_d"]) < 1e-6 * pts[5]["dem_lambda_d"], "analyze: the same exp decay length")
check(an["inserted"] - an["removed"] > 50 and an["events"] > an["inserted"], "analyze: grains inserted and removed, events recorded")
# Regression against the stored references: this run (the default seed) against the mean of an
# ensemble of seeds, within 3 of its standard deviations (scripts/regenerate-references.sh says why).
ref = json.load(open(refpath))
widen = 3 * math.sqrt(1 + 1 / ref["seeds"])
for r in ref["points"]:
    p = pts.get(r["R"])
    if p is None:
        check(False, f"R={r['R']} missing"); continue
    tol_a = widen * r["alpha_sd_deg"]
    check(abs(p["dem_alpha_deg"] - r["alpha_deg"]) <= tol_a,
          f"R={r['R']}: alpha {p['dem_alpha_deg']:.3f} vs reference {r['alpha_deg']:.3f} +- {tol_a:.2f} ({ref['command']})")
    tol_l = widen * r["lambda_sd_d"]
    check(abs(p["dem_lambda_d"] - r["lambda_d"]) <= tol_l,
          f"R={r['R']}: lambda {p['dem_lambda_d']:.3f} vs reference {r['lambda_d']:.3f} +- {tol_l:.2f} ({ref['command']})")
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
PY
