#!/usr/bin/env bash
# Regenerates tests/reference/quick_paired_fast.json, the stored decay lengths and angles that the
# regression test `study_quick_paired_fast` compares against (an ensemble of SEEDS = 8 seeds, ~2 min
# on 2 cores), and tests/reference/fig4_24_26_fast.json (the 3D pile's angles, test `study_3d_fast`).
# Run it only after a deliberate change of the physics, and say why in the commit.
# Usage: bash scripts/regenerate-references.sh [build-dir]   (env: SEEDS=8, WHICH=all | quick | 3d)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=$(mktemp -d)
# The quick study's piles are chaotic: builds that differ only in the order of floating-point sums
# give different piles, and one 1.5 s pile's alpha scatters by ~4-5 deg between seeds, far more than
# its own standard error says (the autocorrelation time of one short run cannot see it). So the
# reference is an ensemble: the study at the default seed and at SEEDS-1 others, and the test
# compares its one run (default seed) with the ensemble's mean, to 3 ensemble standard deviations.
which=${WHICH:-all}
seeds=${SEEDS:-8}
if [[ $which != 3d ]]; then
for ((s = 0; s < seeds; ++s)); do
  toml="$out/quick_paired_$s.toml"
  if ((s == 0)); then cp studies/quick_paired.toml "$toml"; else sed "s/^\[set\]$/[set]\n\"sim.seed\" = $((1000 + s))/" studies/quick_paired.toml > "$toml"; fi
  "$build/magpile" study run "$toml" --fast --jobs 2 --out "$out/seed_$s" --no-plot --json > "$out/study_$s.json"
done
/usr/bin/python3 - "$out" "$seeds" tests/reference/quick_paired_fast.json <<'PY'
import json, statistics, sys
out, n, dest = sys.argv[1], int(sys.argv[2]), sys.argv[3]
runs = [json.load(open(f"{out}/study_{s}.json"))["paired"]["points"] for s in range(n)]
points = []
for k, p0 in enumerate(runs[0]):
    a = [r[k]["dem_alpha_deg"] for r in runs]
    l = [r[k]["dem_lambda_d"] for r in runs]
    points.append({"R": p0["R"], "alpha_deg": statistics.mean(a), "alpha_sd_deg": statistics.stdev(a),
                   "lambda_d": statistics.mean(l), "lambda_sd_d": statistics.stdev(l),
                   "default_seed": {"alpha_deg": p0["dem_alpha_deg"], "alpha_sem_deg": p0["dem_alpha_sem_deg"],
                                    "lambda_d": p0["dem_lambda_d"], "lambda_err_d": p0["dem_lambda_err_d"]}})
ref = {
    "command": "bash scripts/regenerate-references.sh",
    "study": "studies/quick_paired.toml --fast",
    "seeds": n,
    "tolerance_note": ("one run (the default seed) against the mean of the ensemble of `seeds` runs (the default "
                       "seed and seeds-1 others), within 3 ensemble standard deviations x sqrt(1 + 1/seeds). "
                       "These 1.5 s piles are chaotic: their spread between seeds, not a run's own standard "
                       "error, is what a rounding-level change of the forces moves a run by."),
    "points": points,
}
json.dump(ref, open(dest, "w"), indent=2)
print("wrote", dest)
PY
fi
# The 3D pile (studies/fig4_24_26.toml --fast), checked by tests/study_3d_fast.sh.
if [[ $which != quick ]]; then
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
fi
rm -rf "$out"
