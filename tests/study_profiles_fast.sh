#!/usr/bin/env bash
# Studies whose figure is a profile against height or depth ([plot] script): fig4_10_12 (F_total and F_net,
# Figs 4.10 and 4.12) and fig4_13 (v_x(z), Fig 4.13) in fast mode. Each must exit 0 and draw its figure; the
# ensemble table must carry each point's mean profiles bin by bin; the dipole force in the bulk must be
# attractive (F_total and F_net < 0 at R > 0: the cancellation of §4.2.6 is partial, never a repulsion).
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
echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
