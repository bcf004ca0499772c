#!/bin/bash
# The benchmark programs in a tiny mode (CI checks that they build and run, not how fast):
# a 150-grain heap, a few steps of each phase, a few near dipole sums, the thread probe for 0.05 s, MTS
# accuracy at k = 1, 5.
# Usage: bench/tiny.sh <build dir>   (ctest: bench_tiny)
set -euo pipefail
BUILD="$(realpath "$1")"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
"$BUILD/magpile" dem settle --set settle.n=150 --set settle.width=12 --set container.length=0.03 --set sim.seed=7 \
  -o "$work/heap.h5" --json > /dev/null 2> "$work/settle.err" || { cat "$work/settle.err"; exit 1; }
"$BUILD/bench/dem_phases" "$work/heap.h5" --reps 2 --steps 20 --steps-contact 20 --set magnet.R=5 --set container.length=0.03 \
  > "$work/phases.json"
"$BUILD/bench/dipole_sum_bench" "$work/heap.h5" --part near --reps 3 --set magnet.R=5 --set container.length=0.03 \
  --set magnet.mts_every=20 --set magnet.mts_split=2.5 > "$work/dsum.json"
"$BUILD/bench/mts_accuracy" "$work/heap.h5" --steps 10 --k 1,5 --set magnet.R=5 --set container.length=0.03 > "$work/mts.json"
OMP_NUM_THREADS=2 "$BUILD/bench/thread_probe" --seconds 0.05 > "$work/probe.json"
/usr/bin/python3 - "$work" <<'PY'
import json, os, sys
w = sys.argv[1]
ph = json.load(open(os.path.join(w, "phases.json")))
assert 100 < ph["with_dipoles"]["grains"] <= 150 and ph["with_dipoles"]["step_ms"]["cpu"] > 0, ph
assert ph["with_dipoles"]["magnet_pairs_inside"] > 0
ds = json.load(open(os.path.join(w, "dsum.json")))
assert ds["part"] == "near" and ds["us_per_call"] > 0 and ds["pairs_computed"] > 0 and ds["sum_abs_force_N"] > 0, ds
mts = [json.loads(l) for l in open(os.path.join(w, "mts.json")) if l.strip()]
assert len(mts) == 2, mts
pr = json.load(open(os.path.join(w, "probe.json")))
assert pr["fma_throughput"]["speedup_two_threads"] > 0 and pr["fma_latency"]["gflops_one_thread"] > 0
assert pr["core_to_core"] is None or pr["core_to_core"]["ping_pong_ns"] > 0, pr
print("bench tiny: dem_phases, dipole_sum_bench, mts_accuracy and thread_probe ran")
PY
