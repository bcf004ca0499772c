#!/bin/bash
# magpile against LAMMPS on the same frozen 2D pile, in one run:
#   1. a settled heap of ~1000 grains from `magpile dem settle` (fixed seed; settled without
#      magnetism), its velocities zeroed -> frozen.h5, and the same grains as a LAMMPS data file;
#   2. per-particle forces of one evaluation on that frozen configuration (LAMMPS `run 0`,
#      `magpile dem forces -o`), contacts + gravity, then contacts + gravity + dipoles at R = 5;
#   3. timed steps from the same state in both codes (one LAMMPS rank, OMP_NUM_THREADS=1, one
#      magpile thread), contacts only and with dipoles: per-step ratio magpile / LAMMPS, and the
#      dipole cost per pair inside the cutoff.
# Usage: bench/lammps_compare.sh   (env: BUILD=build-bench OUT=bench/out/lammps N=1040 SEED=4711
#        STEPS_CONTACT=20000 STEPS_DIPOLE=5000 R=5). Needs /usr/bin/python3 with h5py + numpy.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build-bench}"
OUT="${OUT:-$ROOT/bench/out/lammps}"
N="${N:-1040}" SEED="${SEED:-4711}" R="${R:-5}"
STEPS_CONTACT="${STEPS_CONTACT:-20000}" STEPS_DIPOLE="${STEPS_DIPOLE:-5000}"
IN="$ROOT/bench/lammps/in.magpile"
# shellcheck source=bench/lammps_setup.sh
source "$ROOT/bench/lammps_setup.sh"
echo "# magpile $(git -C "$ROOT" rev-parse --short HEAD) ($BUILD); $(lmp -h | grep -m1 'Large-scale' || true) $(lmp -h | grep -m1 -o '[0-9]* [A-Z][a-z][a-z] 20[0-9][0-9]' || true)"

# The same box in every magpile call (grains with x > L would be removed).
SETS=(--set container.length=0.08 --set sim.seed="$SEED")

# --- 1. configuration -------------------------------------------------------------------------
"$MAGPILE" dem settle --set settle.n="$N" --set settle.width=40 "${SETS[@]}" -o settle.h5 --json 2> /dev/null > settle.json
$PY "$IO" settled settle.json
QQR2E=$(lmp -in "$ROOT/bench/lammps/in.qqr2e" -log none | awk '/^qqr2e/ {print $2}')
echo "LAMMPS units si qqr2e = $QQR2E (in.dipole assumed 8.987551792e9)"
$PY "$IO" prepare settle.h5 frozen.h5 pile.data "$R" "$QQR2E"
PAIRS=$($PY "$IO" pairs frozen.h5 0.010)
NG=$(grep -m1 ' atoms' pile.data | cut -d' ' -f1)
echo "dipole pairs with r < 10 mm: $PAIRS ($(awk -v p="$PAIRS" -v n="$NG" 'BEGIN{printf "%.1f", 2*p/n}') neighbours per grain)"

# --- 2. forces on the frozen configuration ----------------------------------------------------
for dp in 0 1; do
  lmp -in "$IN" -var data pile.data -var dipoles $dp -var dump lammps_forces_$dp.dump -log log.forces_$dp > /dev/null
done
"$MAGPILE" dem forces -i frozen.h5 "${SETS[@]}" --set magnet.R=0 -o magpile_forces_0.h5 --json > /dev/null
"$MAGPILE" dem forces -i frozen.h5 "${SETS[@]}" --set magnet.R="$R" -o magpile_forces_1.h5 --json > /dev/null
$PY "$IO" compare magpile_forces_0.h5 lammps_forces_0.dump "contacts + gravity"
$PY "$IO" compare magpile_forces_1.h5 lammps_forces_1.dump "contacts + gravity + dipoles R=$R"

# --- 3. timed steps ---------------------------------------------------------------------------
lammps_ms() {  # dipoles steps -> "wall_ms cpu_ms pair_pct neigh_pct own_cpu_ms" (own: Loop time x CPU use)
  local cpu0 cpuN
  cpu0=$(cpu_of lmp -in "$IN" -var data pile.data -var dipoles "$1" -var nsteps 1 -log log.t0_$1)
  cpuN=$(cpu_of lmp -in "$IN" -var data pile.data -var dipoles "$1" -var nsteps "$2" -log log.t_$1)
  awk -v n="$2" -v c0="$cpu0" -v cN="$cpuN" '/^Loop time of/ {w=$4} /% CPU use/ {u=$1+0} /^Pair  *\|/ {p=$NF}
      /^Neigh  *\|/ {q=$NF} END {printf "%.5f %.5f %s %s %.5f\n", 1e3*w/n, 1e3*(cN-c0)/(n-1), p, q, 1e3*w*u/100/n}' log.t_$1
}
magpile_ms() {  # R steps [--set ...] -> "wall_ms cpu_ms builds"
  local cpu0 cpuN R=$1 n=$2 tag
  shift 2
  tag="$R$(echo "$@" | tr -cd '[:alnum:]')"
  cpu0=$(cpu_of "$MAGPILE" dem forces -i frozen.h5 "${SETS[@]}" --set magnet.R="$R" "$@" --steps 1 --json)
  cpuN=$(/usr/bin/time -f '%U %S' -o cpu.txt "$MAGPILE" dem forces -i frozen.h5 "${SETS[@]}" --set magnet.R="$R" "$@" \
         --steps "$n" --json > magpile_t_$tag.json; awk '{print $1 + $2}' cpu.txt)
  $PY "$IO" timing magpile_t_$tag.json "$n" "$cpu0" "$cpuN"
}
read -r LCw LCc LCpair LCneigh LCown <<< "$(lammps_ms 0 "$STEPS_CONTACT")"
read -r MCw MCc MCb <<< "$(magpile_ms 0 "$STEPS_CONTACT")"
read -r LDw LDc LDpair LDneigh LDown <<< "$(lammps_ms 1 "$STEPS_DIPOLE")"
read -r MDw MDc MDb <<< "$(magpile_ms "$R" "$STEPS_DIPOLE")"
echo
echo "timed steps from the frozen state, one thread/rank (ms/step; wall = each code's own clock,"
echo "cpu = (user+sys of an N-step run - of a 1-step run)/(N-1); the machine is shared: trust cpu more)"
printf '%-22s %10s %10s %10s %10s %14s %14s\n' case "LAMMPS wall" "cpu" "magpile wall" "cpu" "ratio m/L wall" "ratio m/L cpu"
awk -v a="$LCw" -v b="$LCc" -v c="$MCw" -v d="$MCc" -v s="$STEPS_CONTACT" 'BEGIN{printf "%-22s %10.4f %10.4f %10.4f %10.4f %14.3f %14.3f\n", "contacts ("s" steps)", a, b, c, d, c/a, d/b}'
awk -v a="$LDw" -v b="$LDc" -v c="$MDw" -v d="$MDc" -v s="$STEPS_DIPOLE" -v R="$R" 'BEGIN{printf "%-22s %10.4f %10.4f %10.4f %10.4f %14.3f %14.3f\n", "dipoles R="R" ("s" steps)", a, b, c, d, c/a, d/b}'
echo "LAMMPS's own CPU figure (Loop time x CPU use): ${LCown} ms/step (contacts), ${LDown} ms/step (dipoles)"
echo "LAMMPS time in Pair: ${LCpair}% (contacts), ${LDpair}% (dipoles); Neigh: ${LCneigh}%, ${LDneigh}%"
echo "magpile list builds (contact/magnet): contacts run $MCb, dipole run $MDb"
awk -v p="$PAIRS" -v lw="$LDw" -v lc="$LDc" -v lcw="$LCw" -v lcc="$LCc" -v mw="$MDw" -v mc="$MDc" -v mcw="$MCw" -v mcc="$MCc" 'BEGIN{
  printf "dipole part per pair inside the cutoff ((dipoles - contacts)/%d pairs): LAMMPS %.2f ns (cpu %.2f), magpile %.2f ns (cpu %.2f)\n",
    p, 1e6*(lw-lcw)/p, 1e6*(lc-lcc)/p, 1e6*(mw-mcw)/p, 1e6*(mc-mcc)/p }'

# --- 4. multiple time stepping (impulse r-RESPA, magnet.mts_every = k) -------------------------
# Same start, split at MTS_SPLIT d with a 1 d switch; the accuracy of each k is bench/mts_accuracy's.
MTS_K="${MTS_K:-10 20 50}" MTS_SPLIT="${MTS_SPLIT:-2.5}"
echo
echo "multiple time stepping, dipoles R=$R ($STEPS_DIPOLE steps; split $MTS_SPLIT d, switch 1 d; ms/step, one thread)"
printf '%-22s %10s %10s %14s %14s\n' case "magpile wall" "cpu" "ratio m/L wall" "ratio m/L cpu"
for k in $MTS_K; do
  read -r Kw Kc Kb <<< "$(magpile_ms "$R" "$STEPS_DIPOLE" --set magnet.mts_every="$k" --set magnet.mts_split="$MTS_SPLIT" --set magnet.mts_switch=1)"
  awk -v k="$k" -v a="$LDw" -v b="$LDc" -v c="$Kw" -v d="$Kc" 'BEGIN{printf "%-22s %10.4f %10.4f %14.3f %14.3f   (%.1fx / %.1fx faster)\n", "MTS k="k, c, d, c/a, d/b, a/c, b/d}'
done
