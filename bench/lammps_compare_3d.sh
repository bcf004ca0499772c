#!/bin/bash
# magpile against LAMMPS on the same frozen 3D heap (the 3D counterpart of bench/lammps_compare.sh),
# in one run:
#   1. a settled 3D heap of ~2500 grains between front and back walls W = 10 d apart, from
#      `magpile dem settle --preset 3d` (Table 2.2 laws: linear spring, linear damping, viscous
#      friction; fixed seed; settled without magnetism), its velocities zeroed -> frozen3d.h5, and
#      the same grains as a LAMMPS data file (dimension 3, hybrid sphere dipole, moments along y);
#   2. per-particle forces of one evaluation on that frozen configuration (LAMMPS `run 0`,
#      `magpile dem forces -o`), contacts + walls + gravity, then with dipoles at R = 5: must agree
#      to TOL relative;
#   3. the damping relation checked the same way: the heap with random velocities, friction off
#      (mu = mu_w = 0), so each force is elastic + normal damping + gravity (must agree to TOL);
#      with friction, fast grains (contacts at the Coulomb cap: the same law in both) and slow ones
#      (the viscous branch, where the two codes' coefficients differ by design): reported only;
#   4. timed steps from the frozen state in both codes (one LAMMPS rank, OMP_NUM_THREADS=1, one
#      magpile thread): contacts only, dipoles R = 5 (k = 1), and magpile with multiple time
#      stepping (MTS_K, split MTS_SPLIT d, switch 1 d): ms/step, ratio magpile / LAMMPS, ns per
#      dipole pair inside the cutoff;
#      With THREADS=n (n > 1) the MTS steps are timed on n magpile threads as well (wall clock: what a user
#      with n cores waits; LAMMPS stays on one rank);
#   5. (TWO_D=1) magpile's 2D ms/step on the 1040-grain heap of bench/lammps_compare.sh in the
#      same run, next to the 3D figures.
# Usage: bench/lammps_compare_3d.sh   (env: BUILD=build-bench OUT=bench/out/lammps3d N=2500
#        SEED=4711 R=5 WIDTH=8e-3 LENGTH=0.04 SETTLE_WIDTH=20 SETTLE_TIME=0.3 STEPS_CONTACT=5000
#        STEPS_DIPOLE=1000 MTS_K=20 MTS_SPLIT=2.5 SIGMA=0.05 SIGMA_SLOW=2e-5 TOL=1e-6 TWO_D=1).
#        Exit status 1 if a force check fails. Needs /usr/bin/python3 with h5py + numpy.
#        Tiny mode (checks that everything runs; timings mean nothing): OUT=/tmp/l3 N=200
#        STEPS_CONTACT=20 STEPS_DIPOLE=10 TWO_D=0 bench/lammps_compare_3d.sh
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build-bench}"
OUT="${OUT:-$ROOT/bench/out/lammps3d}"
N="${N:-2500}" SEED="${SEED:-4711}" R="${R:-5}" WIDTH="${WIDTH:-8e-3}" LENGTH="${LENGTH:-0.04}"
SETTLE_WIDTH="${SETTLE_WIDTH:-20}" SETTLE_TIME="${SETTLE_TIME:-0.3}" THREADS="${THREADS:-1}"
STEPS_CONTACT="${STEPS_CONTACT:-5000}" STEPS_DIPOLE="${STEPS_DIPOLE:-1000}"
MTS_K="${MTS_K:-20}" MTS_SPLIT="${MTS_SPLIT:-2.5}" SIGMA="${SIGMA:-0.05}" TOL="${TOL:-1e-6}" TWO_D="${TWO_D:-1}"
IN="$ROOT/bench/lammps/in.magpile3d"
# shellcheck source=bench/lammps_setup.sh
source "$ROOT/bench/lammps_setup.sh"
echo "# magpile $(git -C "$ROOT" rev-parse --short HEAD) ($BUILD; uncommitted files under particles/ core/ at this moment:" \
     "$(git -C "$ROOT" status --porcelain -- particles core | wc -l); binary built $(date -u -r "$MAGPILE" +%FT%TZ)); LAMMPS $(lmp -h | grep -m1 -o '[0-9]* [A-Z][a-z][a-z] 20[0-9][0-9]' || true)"

# The same box and laws in every magpile call (grains with x > L would be removed).
SETS=(--preset 3d --set container.width="$WIDTH" --set container.length="$LENGTH" --set sim.seed="$SEED")
FAILED=0
check() { $PY "$IO" compare3d "$@" || FAILED=1; }

# --- 1. configuration -------------------------------------------------------------------------
"$MAGPILE" dem settle "${SETS[@]}" --set settle.n="$N" --set settle.width="$SETTLE_WIDTH" \
  --set settle.time="$SETTLE_TIME" -o settle3d.h5 --json 2> /dev/null > settle3d.json
$PY "$IO" settled settle3d.json
QQR2E=$(lmp -in "$ROOT/bench/lammps/in.qqr2e" -log none | awk '/^qqr2e/ {print $2}')
echo "LAMMPS units si qqr2e = $QQR2E"
$PY "$IO" prepare3d settle3d.h5 frozen3d.h5 pile3d.data "$R" "$QQR2E"
read -r -a VARS <<< "$($PY "$IO" lmpvars3d frozen3d.h5)"
$PY "$IO" models3d frozen3d.h5
CUT=$(awk '{for (i = 1; i < NF; i++) if ($i == "cut") print $(i + 1)}' <<< "${VARS[*]}")
PAIRS=$($PY "$IO" pairs3d frozen3d.h5 "$CUT")
NG=$(grep -m1 ' atoms' pile3d.data | cut -d' ' -f1)
echo "dipole pairs with r < $CUT m: $PAIRS ($(awk -v p="$PAIRS" -v n="$NG" 'BEGIN{printf "%.1f", 2*p/n}') neighbours per grain)"

# --- 2. forces on the frozen configuration ----------------------------------------------------
for dp in 0 1; do
  lmp -in "$IN" -var data pile3d.data -var dipoles $dp -var dump lammps_forces_$dp.dump "${VARS[@]}" -log log.forces_$dp > /dev/null
done
"$MAGPILE" dem forces -i frozen3d.h5 "${SETS[@]}" --set magnet.R=0 -o magpile_forces_0.h5 --json > /dev/null
"$MAGPILE" dem forces -i frozen3d.h5 "${SETS[@]}" --set magnet.R="$R" -o magpile_forces_1.h5 --json > /dev/null
check magpile_forces_0.h5 lammps_forces_0.dump "frozen: contacts + walls + gravity" "$TOL"
check magpile_forces_1.h5 lammps_forces_1.dump "frozen: contacts + walls + gravity + dipoles R=$R" "$TOL"

# --- 3. damping and friction with moving grains (R = 0) ---------------------------------------
# Random velocities on the mobile grains. With friction off the forces are elastic + normal damping
# + gravity: a check of the damping relation (in.magpile3d: tsuji cor with alpha(cor) = 2 zeta).
# With friction on, a contact whose slip |v_t| exceeds mu |F_n| / lambda_eff is at the Coulomb
# cap, the same in both codes; below it the friction is on its viscous branch, where the two
# codes' coefficients differ (models3d). Fast grains (SIGMA) put nearly every contact at the cap,
# slow ones (SIGMA_SLOW) nearly every contact on the viscous branch: both reported, not checked.
SIGMA_SLOW="${SIGMA_SLOW:-2e-5}"
NOFRIC=(--set friction.mu=0 --set walls.mu=0)
read -r -a VARS0 <<< "$($PY "$IO" lmpvars3d frozen3d.h5 friction.mu=0 walls.mu=0)"
moving() {  # tag sigma "label" mode [magpile --set ...]: one LAMMPS and one magpile evaluation, compared
  local tag=$1 sigma=$2 label=$3 mode=$4 vars=("${VARS[@]}")
  shift 4
  [ $# -gt 0 ] && vars=("${VARS0[@]}")
  $PY "$IO" kick3d frozen3d.h5 moving_$tag.h5 moving_$tag.data 0 "$QQR2E" "$sigma" "$SEED" > /dev/null
  lmp -in "$IN" -var data moving_$tag.data -var dipoles 0 -var dump lammps_moving_$tag.dump "${vars[@]}" -log log.moving_$tag > /dev/null
  "$MAGPILE" dem forces -i moving_$tag.h5 "${SETS[@]}" "$@" -o magpile_moving_$tag.h5 --json > /dev/null
  check magpile_moving_$tag.h5 lammps_moving_$tag.dump "$label" "$TOL" "$mode"
}
moving nofric "$SIGMA" "moving (sigma $SIGMA m/s), mu = mu_w = 0: elastic + normal damping + gravity" check "${NOFRIC[@]}"
moving fast "$SIGMA" "moving (sigma $SIGMA m/s), friction: nearly all contacts at the Coulomb cap" report
moving slow "$SIGMA_SLOW" "moving (sigma $SIGMA_SLOW m/s), friction on its viscous branch (coefficients differ)" report

# --- 4. timed steps ---------------------------------------------------------------------------
lammps_ms() {  # dipoles steps -> "wall_ms cpu_ms pair_pct neigh_pct own_cpu_ms" (own: Loop time x CPU use)
  local cpu0 cpuN
  cpu0=$(cpu_of lmp -in "$IN" -var data pile3d.data -var dipoles "$1" -var nsteps 1 "${VARS[@]}" -log log.t0_$1)
  cpuN=$(cpu_of lmp -in "$IN" -var data pile3d.data -var dipoles "$1" -var nsteps "$2" "${VARS[@]}" -log log.t_$1)
  awk -v n="$2" -v c0="$cpu0" -v cN="$cpuN" '/^Loop time of/ {w=$4} /% CPU use/ {u=$1+0} /^Pair  *\|/ {p=$NF}
      /^Neigh  *\|/ {q=$NF} END {printf "%.5f %.5f %s %s %.5f\n", 1e3*w/n, 1e3*(cN-c0)/(n-1), p, q, 1e3*w*u/100/n}' log.t_$1
}
magpile_ms() {  # input R steps [--set ...] -> "wall_ms cpu_ms builds"
  local cpu0 cpuN in=$1 R=$2 n=$3 tag
  shift 3
  tag="$R$(echo "$@" | tr -cd '[:alnum:]')"
  cpu0=$(cpu_of "$MAGPILE" dem forces -i "$in" --set magnet.R="$R" "$@" --steps 1 --json)
  cpuN=$(/usr/bin/time -f '%U %S' -o cpu.txt "$MAGPILE" dem forces -i "$in" --set magnet.R="$R" "$@" \
         --steps "$n" --json > magpile_t_$tag.json; awk '{print $1 + $2}' cpu.txt)
  $PY "$IO" timing magpile_t_$tag.json "$n" "$cpu0" "$cpuN"
}
MTS=(--set magnet.mts_every="$MTS_K" --set magnet.mts_split="$MTS_SPLIT" --set magnet.mts_switch=1)
read -r LCw LCc LCpair LCneigh LCown <<< "$(lammps_ms 0 "$STEPS_CONTACT")"
read -r MCw MCc MCb <<< "$(magpile_ms frozen3d.h5 0 "$STEPS_CONTACT" "${SETS[@]}")"
read -r LDw LDc LDpair LDneigh LDown <<< "$(lammps_ms 1 "$STEPS_DIPOLE")"
read -r MDw MDc MDb <<< "$(magpile_ms frozen3d.h5 "$R" "$STEPS_DIPOLE" "${SETS[@]}")"
read -r MKw MKc MKb <<< "$(magpile_ms frozen3d.h5 "$R" "$STEPS_DIPOLE" "${SETS[@]}" "${MTS[@]}")"
echo
echo "3D, $NG grains, W = $WIDTH m: timed steps from the frozen state, one thread/rank (ms/step; wall = each"
echo "code's own clock, cpu = (user+sys of an N-step run - of a 1-step run)/(N-1); the machine is shared: trust cpu more)"
printf '%-26s %10s %10s %10s %10s %14s %14s\n' case "LAMMPS wall" "cpu" "magpile wall" "cpu" "ratio m/L wall" "ratio m/L cpu"
row() { awk -v t="$1" -v a="$2" -v b="$3" -v c="$4" -v d="$5" 'BEGIN{printf "%-26s %10.4f %10.4f %10.4f %10.4f %14.4f %14.4f   (%.1fx / %.1fx faster)\n", t, a, b, c, d, c/a, d/b, a/c, b/d}'; }
row "contacts ($STEPS_CONTACT steps)" "$LCw" "$LCc" "$MCw" "$MCc"
row "dipoles R=$R k=1 ($STEPS_DIPOLE st)" "$LDw" "$LDc" "$MDw" "$MDc"
row "dipoles R=$R MTS k=$MTS_K" "$LDw" "$LDc" "$MKw" "$MKc"
if [ "$THREADS" -gt 1 ]; then
  # n threads: the wall clock per step (the CPU time of n threads is n times the wall's).
  read -r MTw _ MTb <<< "$(OMP_NUM_THREADS=$THREADS magpile_ms frozen3d.h5 "$R" "$STEPS_DIPOLE" "${SETS[@]}" "${MTS[@]}")"
  awk -v t="dipoles MTS, $THREADS threads" -v a="$LDw" -v c="$MTw" -v k="$MKw" 'BEGIN{printf "%-26s %10.4f %10s %10.4f %10s %14.4f %14s   (%.1fx faster than LAMMPS; %.2fx one thread)\n", t, a, "-", c, "-", c/a, "-", a/c, k/c}'
fi
echo "LAMMPS's own CPU figure (Loop time x CPU use): ${LCown} ms/step (contacts), ${LDown} ms/step (dipoles)"
echo "LAMMPS time in Pair: ${LCpair}% (contacts), ${LDpair}% (dipoles); Neigh: ${LCneigh}%, ${LDneigh}%"
echo "magpile list builds (contact/magnet): contacts run $MCb, dipole run $MDb, MTS run $MKb"
awk -v p="$PAIRS" -v lw="$LDw" -v lc="$LDc" -v lcw="$LCw" -v lcc="$LCc" -v mw="$MDw" -v mc="$MDc" -v mcw="$MCw" -v mcc="$MCc" 'BEGIN{
  printf "dipole part per pair inside the cutoff ((dipoles - contacts)/%d pairs): LAMMPS %.2f ns (cpu %.2f), magpile %.2f ns (cpu %.2f)\n",
    p, 1e6*(lw-lcw)/p, 1e6*(lc-lcc)/p, 1e6*(mw-mcw)/p, 1e6*(mc-mcc)/p }'

# --- 5. magpile 2D in the same run ------------------------------------------------------------
if [ "$TWO_D" = 1 ]; then
  SETS2=(--set container.length=0.08 --set sim.seed="$SEED")
  "$MAGPILE" dem settle --set settle.n=1040 --set settle.width=40 "${SETS2[@]}" -o settle2d.h5 --json 2> /dev/null > settle2d.json
  $PY "$IO" prepare settle2d.h5 frozen2d.h5 pile2d.data "$R" "$QQR2E" > /dev/null
  N2=$($PY -c "import h5py; print(len(h5py.File('frozen2d.h5')['/final/x']))")
  read -r TCw TCc TCb <<< "$(magpile_ms frozen2d.h5 0 "$STEPS_CONTACT" "${SETS2[@]}")"
  read -r TDw TDc TDb <<< "$(magpile_ms frozen2d.h5 "$R" "$STEPS_DIPOLE" "${SETS2[@]}")"
  read -r TKw TKc TKb <<< "$(magpile_ms frozen2d.h5 "$R" "$STEPS_DIPOLE" "${SETS2[@]}" "${MTS[@]}")"
  echo
  echo "magpile, same run, one thread: ms/step wall / cpu (and per grain-step, cpu)"
  printf '%-22s %24s %24s\n' case "2D, $N2 grains" "3D, $NG grains"
  pair_row() { awk -v t="$1" -v a="$2" -v b="$3" -v c="$4" -v d="$5" -v n2="$N2" -v n3="$NG" \
    'BEGIN{printf "%-22s %9.4f / %7.4f (%4.0f ns) %9.4f / %7.4f (%4.0f ns)\n", t, a, b, 1e6*b/n2, c, d, 1e6*d/n3}'; }
  pair_row "contacts" "$TCw" "$TCc" "$MCw" "$MCc"
  pair_row "dipoles R=$R k=1" "$TDw" "$TDc" "$MDw" "$MDc"
  pair_row "dipoles R=$R MTS k=$MTS_K" "$TKw" "$TKc" "$MKw" "$MKc"
fi
[ "$FAILED" = 0 ] || { echo "a force check FAILED" >&2; exit 1; }
