#!/usr/bin/env bash
# The 3D pile in the study runner (studies/fig4_24_26.toml --fast: L = 10 d, W = 3 d, R = 0 and 2, 1.5 s),
# the regression test of its angles against tests/reference/fig4_24_26_fast.json
# (regenerate with: bash scripts/regenerate-references.sh), its records' 3D profiles and their figure; and the
# static beds of studies/fig4_22_23.toml --fast in the ledger.
set -u
bin=$(realpath "$1"); src=$(realpath "$2")
py=/usr/bin/python3
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
"$bin" study run "$src/studies/fig4_24_26.toml" --fast --jobs 2 --out "$work" --no-plot --json > "$work/study.json" 2> "$work/err" \
  || { echo "FAIL: study run exited $?"; tail -20 "$work/err"; exit 1; }
"$py" - "$work" "$src/tests/reference/fig4_24_26_fast.json" <<'PY'
import json, math, os, sys
import h5py
work, refpath = sys.argv[1], sys.argv[2]
ref = json.load(open(refpath))
failed = 0
def check(cond, what):
    global failed
    if not cond:
        failed += 1
        print("FAIL:", what)
d = os.path.join(work, "fig4_24_26-fast")
for p in ref["points"]:
    f = h5py.File(os.path.join(d, f"magnet.R_{p['R']:g}.h5"), "r")
    W = f["/parameters"].attrs["container.width"]
    g = f["/final"]
    z, dia = g["z"][()], g["diameter"][()]
    # Physics: every grain between the front and back walls (overlap < 10 % of d), the pile spans the box.
    check(len(z) > 50, f"R = {p['R']}: a pile ({len(z)} grains)")
    check(bool((z > 0.4 * dia).all() and (z < W - 0.4 * dia).all()), f"R = {p['R']}: grains inside the walls")
    a, s = f["/repose"].attrs["alpha_mean_deg"], f["/repose"].attrs["alpha_sem_deg"]
    lim = 3 * math.hypot(s, p["alpha_sem_deg"]) + ref["alpha_scatter_deg"]
    check(abs(a - p["alpha_deg"]) <= lim, f"R = {p['R']}: alpha {a:.2f} deg against the reference {p['alpha_deg']:.2f} +- {lim:.2f}")
    print(f"R = {p['R']}: alpha = {a:.2f} +- {s:.2f} deg (reference {p['alpha_deg']:.2f}), {len(z)} grains")
# The ledger's 3D records carry the profiles across the width (Figs 4.31-4.36, coupling/run_summary.cpp):
# one volume fraction per z bin, each a fraction; one speed per normalised position.
for p in ref["points"]:
    rec = json.load(open(os.path.join(d, "ledger", "fig4_24_26", f"magnet.R_{p['R']:g}.json")))
    pr = rec["profiles"]
    n = len(pr.get("profile3d_z", []))
    check(n > 0 and len(pr.get("profile3d_volume_fraction_surface", [])) == n == len(pr.get("profile3d_volume_fraction_bulk", [])),
          f"R = {p['R']}: the record's volume fraction across the width ({n} bins)")
    check(all(v is None or 0 <= v < 1 for v in pr.get("profile3d_volume_fraction_bulk", [])), f"R = {p['R']}: volume fractions in [0, 1)")
    check(len(pr.get("profile3d_speed_vs_z_surface", [])) == len(pr.get("profile3d_z_norm", [])) > 0, f"R = {p['R']}: the speed across the width")
sys.exit(1 if failed else 0)
PY
[ $? -eq 0 ] || exit 1
# The ledger's figure of the 3D profiles (plot_profiles3d.py) from those records.
"$bin" results table fig4_24_26 --fast --ledger "$work/fig4_24_26-fast/ledger" --studies "$src/studies" --json > "$work/t3.json" &&
  "$py" "$src/studies/plot_profiles3d.py" "$work/t3.json" "$work/p3.png" > /dev/null 2>&1 &&
  [ "$(head -c 8 "$work/p3.png" | od -An -c | tr -d " ")" = "211PNG\r\n032\n" ] || { echo "FAIL: plot_profiles3d.py drew no figure"; exit 1; }
echo "3D profiles drawn"
# Static beds in the ledger (fig4_22_23 --fast: two realisations of W = 3 d beds at R = 0 and 2): each bed's
# record has its wall forces, and the study's ensemble figure (plot_walls.py) is drawn.
"$bin" study run "$src/studies/fig4_22_23.toml" --fast --jobs 2 --out "$work" --json > "$work/bed.json" 2> "$work/bed.err" \
  || { echo "FAIL: the bed study exited $?"; tail -5 "$work/bed.err"; exit 1; }
"$py" - "$work/fig4_22_23-fast" <<'PY' || exit 1
import glob, json, os, sys
d = sys.argv[1]
recs = [json.load(open(f)) for f in sorted(glob.glob(os.path.join(d, "ledger", "fig4_22_23", "*.json")))]
assert len(recs) == 4, "four bed records, got %d" % len(recs)
for r in recs:
    o = r["observables"]
    assert o["wall_attraction_Fa_Fv"] is not None and "bed_settled" in o and o["grains"] > 0, (r["run_id"], o)
    assert r["provenance"]["git_commit"], r["run_id"]
zero = [r for r in recs if r["swept"]["magnet.R"] == 0]
assert all(r["observables"]["wall_attraction_Fa_mg"] == 0 for r in zero), "no magnetic force on the walls at R = 0"
et = json.load(open(os.path.join(d, "ensemble.json")))
assert any(p["observables"]["wall_normal_Fw_mg"]["n"] > 0 for p in et["points"]), "the ensemble has F_w"
print("bed records:", [(r["run_id"], round(r["observables"]["wall_attraction_Fa_Fv"], 3)) for r in recs])
PY
[ -s "$work/fig4_22_23-fast/fig4_22_23_ensemble.png" ] || { echo "FAIL: no bed figure"; exit 1; }
echo "static beds recorded"

