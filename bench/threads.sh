#!/bin/bash
# Two threads against one, in one run of this script:
#   1. bench/thread_probe: what a second thread gives this machine for register-only arithmetic
#      (FMA throughput and latency chains): ~2x on two real cores, ~1x (throughput) on the two
#      hardware threads of one core; and what handing data between the cores costs (the
#      development VM's two vCPUs move between host placements: a cache-line round trip of
#      ~120 ns in one, ~550 ns in the other, and the two-thread speed-ups below follow it);
#   2. bench/dem_phases on the frozen 1038-grain pile of bench/lammps_compare.sh at R = 5, k = 1 and
#      multiple time stepping (k = 20), OMP_NUM_THREADS = 1 and 2 alternating REPS times, so that a
#      drift of the shared machine's speed hits both alike; the median of the per-pair ratios.
# Usage: bench/threads.sh   (env: BUILD=build-bench OUT=bench/out/threads REPS=5 STEPS=3000
#        CONFIG=<a magpile file with /final>; default: bench/out/lammps/frozen.h5, made by
#        bench/lammps_compare.sh, else a 1040-grain heap settled here; LENGTH=0.08, the container
#        length in m: 0.3 for bench/scaling.sh's heaps)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build-bench}"
OUT="${OUT:-$ROOT/bench/out/threads}"
REPS="${REPS:-5}" STEPS="${STEPS:-3000}" LENGTH="${LENGTH:-0.08}"
PY=/usr/bin/python3
for exe in magpile bench/dem_phases bench/thread_probe; do
  [ -x "$BUILD/$exe" ] || { echo "no $BUILD/$exe: cmake --build $BUILD --target magpile dem_phases thread_probe" >&2; exit 2; }
done
mkdir -p "$OUT"
CONFIG="${CONFIG:-$ROOT/bench/out/lammps/frozen.h5}"
if [ ! -f "$CONFIG" ]; then
  CONFIG="$OUT/heap.h5"
  "$BUILD/magpile" dem settle --set settle.n=1040 --set settle.width=40 --set container.length=0.08 --set sim.seed=4711 \
    -o "$CONFIG" --json > /dev/null 2>&1
fi
echo "# magpile $(git -C "$ROOT" rev-parse --short HEAD) ($BUILD); config $CONFIG; $(nproc) CPUs; load $(cut -d' ' -f1-3 /proc/loadavg)"
"$BUILD/bench/thread_probe" --seconds 1 > "$OUT/probe.json"
$PY - "$OUT/probe.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
for k in ("fma_throughput", "fma_latency"):
    print(f"probe {k:15s} one thread {p[k]['gflops_one_thread']:7.1f} GFLOP/s   two threads {p[k]['speedup_two_threads']:.2f}x")
c = p.get("core_to_core")
if c:
    print(f"probe core_to_core    ping-pong {c['ping_pong_ns']:.0f} ns; 8 KB read after the other core wrote it "
          f"{c['read_8KB_after_other_core_wrote_us']:.2f} us (own {c['read_8KB_after_own_write_us']:.2f}), "
          f"written after it read it {c['write_8KB_after_other_core_read_us']:.2f} us (own {c['write_8KB_after_own_read_us']:.2f})")
PY
MTS=(--set magnet.mts_every=20 --set magnet.mts_split=2.5 --set magnet.mts_switch=1)
for rep in $(seq "$REPS"); do
  for case in k1 mts20; do
    extra=(); [ "$case" = mts20 ] && extra=("${MTS[@]}")
    for t in 1 2; do
      OMP_NUM_THREADS=$t "$BUILD/bench/dem_phases" "$CONFIG" --steps "$STEPS" --steps-contact 1000 --set magnet.R=5 \
        --set container.length="$LENGTH" "${extra[@]}" 2> /dev/null > "$OUT/${case}_t${t}_r${rep}.json"
    done
  done
done
$PY - "$OUT" "$REPS" <<'PY'
import json, os, statistics, sys
out, reps = sys.argv[1], int(sys.argv[2])
for case in ("k1", "mts20"):
    one, two, ratio, f1, f2 = [], [], [], [], []
    for r in range(1, reps + 1):
        a = json.load(open(os.path.join(out, f"{case}_t1_r{r}.json")))["with_dipoles"]
        b = json.load(open(os.path.join(out, f"{case}_t2_r{r}.json")))["with_dipoles"]
        one.append(a["step_ms"]["wall"]); two.append(b["step_ms"]["wall"]); ratio.append(one[-1] / two[-1])
        f1.append(a["forces_ms"]["wall"]); f2.append(b["forces_ms"]["wall"])
    print(f"{case:6s} step ms one thread {statistics.median(one):.4f}  two {statistics.median(two):.4f}  "
          f"two/one speed-up median {statistics.median(ratio):.2f}x (range {min(ratio):.2f}-{max(ratio):.2f}); "
          f"forces alone {statistics.median(f1) / statistics.median(f2):.2f}x")
PY
