#!/usr/bin/env bash
# Studies whose figure is a profile against height or depth ([plot] script): fig4_10_12 (F_total and F_net,
# Figs 4.10 and 4.12) and fig4_13 (v_x(z), Fig 4.13) in fast mode. Each must exit 0 and draw its figure; the
# ensemble table must carry each point's mean profiles bin by bin; the dipole force in the bulk must be
# attractive (F_total and F_net < 0 at R > 0: the cancellation of §4.2.6 is partial, never a repulsion).
# And fig4_15_16's slopes per container length and their figure, from the committed ledger.
set -u
bin=$(realpath "$1"); src=$(realpath "$2")
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
passed=0; failed=0
ok() { if eval "$1"; then passed=$((passed+1)); else failed=$((failed+1)); echo "FAIL: $2"; fi; }

for s in fig4_10_12 fig4_13; do
  "$bin" study run "$src/studies/$s.toml" --fast --jobs 2 --out "$work/out" --json > "$work/$s.json" 2> "$work/$s.err"
  ok '[ $? -eq 0 ]' "$s --fast exited 0: $(tail -3 "$work/$s.err")"
  png="$work/out/$s-fast/${s}_ensemble.png"
  ok '[ "$(head -c 8 "$png" 2>/dev/null | od -An -c | tr -d " ")" = "211PNG\r\n032\n" ]' "$s drew its profile figure ($png)"
done
"$MAGPILE_PYTHON" - "$work/out/fig4_10_12-fast/ensemble.json" "$work/out/fig4_13-fast/ensemble.json" <<'PY'
import json, sys
forces, speeds = (json.load(open(f)) for f in sys.argv[1:3])
pts = [p for p in forces["points"] if p["point"] != "base"]
assert pts, "no points in fig4_10_12's ensemble"
for p in pts:
    pr = p["profiles"]
    n = len(pr["height_norm"]["mean"])
    assert n > 0 and len(pr["F_net_Fv"]["mean"]) == n == len(pr["F_net_Fv"]["sem"]), (p["point"], "profile bins")
    for key in ("F_total_bulk_Fv", "F_net_bulk_Fv"):
        v = p["observables"][key]["mean"]
        assert v is not None and v < 0, (p["point"], key, v, "the bulk force must be attractive")
for p in speeds["points"]:
    if p["point"] != "base":
        assert len(p["profiles"]["vx_m_s"]["mean"]) == len(p["profiles"]["depth_d"]["mean"]) > 0, (p["point"], "v_x bins")
print("profiles and signs as expected")
PY
ok '[ $? -eq 0 ]' "ensemble profiles and the sign of the bulk forces"
# A study of slopes per group (fig4_15_16: d alpha_r/dR per container length, Fig 4.16) drawn from the
# committed ledger: one slope per length that has R >= 2 points, and the figure of plot_grouped.py.
"$bin" results table fig4_15_16 --ledger "$src/results" --studies "$src/studies" --json > "$work/sizes.json"
"$MAGPILE_PYTHON" - "$work/sizes.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
f = [f for f in t["fits"] if f["kind"] == "group_slope"]
assert len(f) == 1 and f[0]["group"] == "container.length", f
slopes = [g for g in f[0]["groups"] if g["value"] is not None]
assert len(slopes) >= 2, "fewer than two container lengths with a slope"
assert all(0 < g["value"] < 2 for g in slopes), slopes
assert f[0]["trend"]["verdict"] in ("agrees", "differs", "inconclusive") and f[0]["law"]["verdict"] in ("agrees", "differs", "inconclusive")
print("slopes per container length:", [(g["group_value"], round(g["value"], 3)) for g in slopes])
PY
ok '[ $? -eq 0 ]' "fig4_15_16's slopes per container length from the ledger"
"$bin" results plot fig4_15_16 --ledger "$src/results" --studies "$src/studies" -o "$work/sizes.png" > /dev/null 2>&1
ok '[ "$(head -c 8 "$work/sizes.png" 2>/dev/null | od -An -c | tr -d " ")" = "211PNG\r\n032\n" ]' "fig4_15_16's grouped figure from the ledger"
# The 3D figures from the ledger: dip3d's minima with its frictionless-wall points, and a study of matched
# contrasts (mts3d_check: each base pile's two runs joined).
for s3 in dip3d mts3d_check; do
  "$bin" results plot $s3 --ledger "$src/results" --studies "$src/studies" -o "$work/$s3.png" > /dev/null 2>&1
  ok '[ "$(head -c 8 "$work/'$s3'.png" 2>/dev/null | od -An -c | tr -d " ")" = "211PNG\r\n032\n" ]' "$s3's figure from the ledger"
done
# A study without records has no figure: results plot refuses (exit 2, naming the study) and writes nothing.
mkdir -p "$work/empty-ledger"
"$bin" results plot fig4_18_21 --ledger "$work/empty-ledger" --studies "$src/studies" -o "$work/none.png" > "$work/none.out" 2>&1
rc=$?
ok '[ $rc -eq 2 ] && grep -q "study fig4_18_21 has no records" "$work/none.out" && [ ! -e "$work/none.png" ]' \
  "results plot of a study without records: exit 2 and no file (rc $rc: $(cat "$work/none.out"))"
# results plot --script names another figure script beside the study file, or is refused (exit 2) before drawing.
"$bin" results plot fig4_15_16 --script ../x.py --ledger "$src/results" --studies "$src/studies" -o "$work/bad.png" > "$work/bad.out" 2>&1
rc=$?
ok '[ $rc -eq 2 ] && grep -q "script = '"'"'../x.py'"'"'" "$work/bad.out" && [ ! -e "$work/bad.png" ]' "results plot --script outside the studies: exit 2 (rc $rc)"
# plot_grouped.py on a table with a minimum per width (the 3D dip, studies/minimum_fits.hpp), one width
# with its minimum inside the sweep and one without: the figure is drawn either way.
"$MAGPILE_PYTHON" - "$work/dip.json" <<'PY'
import json, sys
pts, groups = [], []
for W, R0 in ((2.4e-3, 1.4), (8e-3, -1.0)):
    for R in (0, 0.5, 1, 1.5, 2, 3, 5):
        a = 26 + 2 * (R - R0) ** 2
        pts.append({"point": "W%g_R%g" % (W, R), "x": R, "realisations": 2, "swept": {"container.width": W, "walls.mu": 0.5, "magnet.R": R},
                    "observables": {"alpha_r_deg": {"mean": a, "sem": 0.1, "values": [a - 0.1, a + 0.1]}}})
groups.append({"group_value": 2.4e-3, "points": 7, "x_min": 1.4, "x_min_error": 0.05, "value_min": 26.0, "value_min_error": 0.08,
               "depth": 3.92, "depth_error": 0.13, "thesis": 1.5, "tolerance": 0.5, "verdict": "agrees"})
groups.append({"group_value": 8e-3, "points": 7, "x_min": 0.0, "x_min_error": None, "depth": None, "depth_error": None, "thesis": 1.5,
               "tolerance": 0.5, "verdict": "no minimum inside the sweep (its lowest point is an end)"})
t = {"study": "dip", "title": "a constructed dip", "x": "magnet.R", "points": pts,
     "fits": [{"kind": "minimum", "observable": "alpha_r_deg", "x": "magnet.R", "group": "container.width", "select": {"walls.mu": "0.5"},
               "groups": groups}]}
json.dump(t, open(sys.argv[1], "w"))
PY
"$MAGPILE_PYTHON" "$src/studies/plot_grouped.py" "$work/dip.json" "$work/dip.png" > /dev/null 2>&1
ok '[ "$(head -c 8 "$work/dip.png" 2>/dev/null | od -An -c | tr -d " ")" = "211PNG\r\n032\n" ]' "plot_grouped.py draws a table of minima per group"
echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
