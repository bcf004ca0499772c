#!/usr/bin/env bash
# Regenerates tests/reference/quick_paired_fast.json, the stored decay lengths and angles that the
# regression test `study_quick_paired_fast` compares against, and tests/reference/fig4_24_26_fast.json (the
# 3D pile's angles, test `study_3d_fast`). Run it only after a deliberate change of
# the physics, and say why in the commit.   Usage: bash scripts/regenerate-references.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=$(mktemp -d)
"$build/magpile" study run studies/quick_paired.toml --fast --jobs 2 --out "$out" --no-plot --json > "$out/study.json"
/usr/bin/python3 - "$out/study.json" tests/reference/quick_paired_fast.json <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
pts = j["paired"]["points"]
ref = {
    "command": "bash scripts/regenerate-references.sh",
    "study": "studies/quick_paired.toml --fast",
    "tolerance_note": ("alpha within 3 standard errors + alpha_scatter_deg; lambda within 3 standard errors + "
                       "lambda_scatter_rel of itself. The scatter terms are the run-to-run spread of these 1.5 s "
                       "runs between builds that differ only in the order of the floating-point force sums "
                       "(the pile is chaotic): alpha moved by up to 10 deg at R = 2, so alpha guards only "
                       "against gross changes; lambda is the sharper check."),
    "alpha_scatter_deg": 8.0,
    "lambda_scatter_rel": 0.3,
    "points": [{"R": p["R"], "alpha_deg": p["dem_alpha_deg"], "alpha_sem_deg": p["dem_alpha_sem_deg"],
                "lambda_d": p["dem_lambda_d"], "lambda_err_d": p["dem_lambda_err_d"]} for p in pts],
}
json.dump(ref, open(sys.argv[2], "w"), indent=2)
print("wrote", sys.argv[2])
PY
# The 3D pile (studies/fig4_24_26.toml --fast), checked by tests/study_3d_fast.sh.
"$build/magpile" study run studies/fig4_24_26.toml --fast --jobs 2 --out "$out" --no-plot --json > "$out/study3d.json"
/usr/bin/python3 - "$out/fig4_24_26-fast" tests/reference/fig4_24_26_fast.json <<'PY'
import json, sys
import h5py
d = sys.argv[1]
pts = []
for R in (0, 2):
    f = h5py.File(f"{d}/magnet.R_{R}.h5", "r")
    pts.append({"R": R, "alpha_deg": float(f["/repose"].attrs["alpha_mean_deg"]),
                "alpha_sem_deg": float(f["/repose"].attrs["alpha_sem_deg"])})
ref = {
    "command": "bash scripts/regenerate-references.sh",
    "study": "studies/fig4_24_26.toml --fast",
    "tolerance_note": ("alpha within 3 combined standard errors + alpha_scatter_deg: these 1.5 s piles of ~200 "
                       "grains are chaotic, so builds that differ only in the order of floating-point sums give "
                       "different piles; the check guards against gross changes of the 3D physics."),
    "alpha_scatter_deg": 6.0,
    "points": pts,
}
json.dump(ref, open(sys.argv[2], "w"), indent=2)
print("wrote", sys.argv[2])
PY
rm -rf "$out"
