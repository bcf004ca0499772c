#!/bin/bash
# How magpile's step cost grows with the number of grains: settled heaps of N = 500 ...
# 8000 grains (`magpile dem settle`, fixed seed, block width ~ sqrt(N) so the heaps keep their
# shape), then bench/dem_phases on each: force evaluation, list rebuild, output and full steps,
# contacts only and with dipoles at R, as CPU time per particle-step and per dipole pair.
# Usage: bench/scaling.sh   (env: BUILD=build-bench OUT=bench/out/scaling NS="500 1000 2000 4000 8000"
#        R=5 SEED=4711 WORK=800000 (steps with dipoles = WORK/N; contacts only 10x that)).
# Each heap is timed twice: in magpile's own memory order (grains in creation order, as a run
# stores them) and reordered spatially by bench/sort_config.py (same grains): the difference is
# what the force loops lose to cache misses.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build-bench}"
OUT="${OUT:-$ROOT/bench/out/scaling}"
NS="${NS:-500 1000 2000 4000 8000}" R="${R:-5}" SEED="${SEED:-4711}" WORK="${WORK:-800000}"
PY=/usr/bin/python3
export OMP_NUM_THREADS=1
for exe in magpile bench/dem_phases; do
  [ -x "$BUILD/$exe" ] || { echo "no $BUILD/$exe: cmake --build $BUILD --target magpile dem_phases" >&2; exit 2; }
done
mkdir -p "$OUT"
cd "$OUT"
echo "# $(date -u +%FT%TZ) $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg); magpile $(git -C "$ROOT" rev-parse --short HEAD)"
SETS=(--set container.length=0.3 --set sim.seed="$SEED")
for n in $NS; do
  width=$(awk -v n="$n" 'BEGIN{printf "%d", 40*sqrt(n/1000.0)+0.5}')
  [ -f heap_$n.h5 ] || "$BUILD/magpile" dem settle --set settle.n="$n" --set settle.width="$width" "${SETS[@]}" \
    -o heap_$n.h5 --json 2> /dev/null > settle_$n.json
  steps=$(( WORK / n > 20 ? WORK / n : 20 ))
  "$BUILD/bench/dem_phases" heap_$n.h5 --reps 10 --steps "$steps" "${SETS[@]}" --set magnet.R="$R" > phases_$n.json
  $PY "$ROOT/bench/sort_config.py" heap_$n.h5 sorted_$n.h5 > /dev/null
  "$BUILD/bench/dem_phases" sorted_$n.h5 --reps 10 --steps "$steps" "${SETS[@]}" --set magnet.R="$R" > phases_sorted_$n.json
done
$PY - "$R" $NS <<'EOF'
import json, sys
R, ns = sys.argv[1], sys.argv[2:]
print(f"\nCPU time, one thread, R = {R}. forces: one force evaluation at fixed positions (lists valid);"
      f"\nstep: full steps including the list rebuilds the motion of that heap triggered (builds c/m)")
print(f"{'N':>5} {'order':>6} {'cont/gr':>7} {'pairs/gr':>8} | {'contacts ns/p':>13} {'step ns/p':>9} | "
      f"{'dipole ns/p':>11} {'step ns/p':>9} {'ns/pair in':>10} {'ns/pair listed':>14} | "
      f"{'rebuild c+m ns/p':>16} {'output ms':>9} {'steps':>5} {'builds c/m':>10}")
rows = {"as run": [], "sorted": []}
for n in ns:
    for order, f in (("as run", f"phases_{n}.json"), ("sorted", f"phases_sorted_{n}.json")):
        j = json.load(open(f))
        c, d = j["contacts_only"], j["with_dipoles"]
        g = d["grains"]
        fc = 1e6 * c["forces_ms"]["cpu"] / g
        dip = 1e6 * d["dipole_part_ms_cpu"]
        listed = dip / d["magnet_pairs_listed"]
        rows[order].append((g, fc, d["ns_per_dipole_pair_cpu"], listed, c["step_ns_per_particle_cpu"]))
        print(f"{g:>5} {order:>6} {2 * c['contact_pairs_listed'] / g:>7.2f} {2 * d['magnet_pairs_inside'] / g:>8.1f} | "
              f"{fc:>13.1f} {c['step_ns_per_particle_cpu']:>9.1f} | {dip / g:>11.1f} {d['step_ns_per_particle_cpu']:>9.1f} "
              f"{d['ns_per_dipole_pair_cpu']:>10.2f} {listed:>14.2f} | {1e6 * d['rebuild_ms']['cpu'] / g:>16.0f} "
              f"{c.get('output_ms', {}).get('cpu', float('nan')):>9.2f} {d['steps']:>5} "
              f"{d['contact_list_builds']:>4}/{d['magnet_list_builds']:<5}")
for order, r in rows.items():
    (g0, c0, p0, l0, s0), (g1, c1, p1, l1, s1) = r[0], r[-1]
    print(f"{order}: N = {g1} against N = {g0}: contact forces per particle x{c1 / c0:.2f}, dipole cost per pair "
          f"inside x{p1 / p0:.2f}, per listed pair x{l1 / l0:.2f}, contact-only steps per particle x{s1 / s0:.2f} (1.00 = linear)")
EOF
