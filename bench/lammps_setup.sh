# Sourced by bench/lammps_compare.sh and bench/lammps_compare_3d.sh (after they set ROOT, BUILD, OUT and IN):
# the shared set-up of a magpile-against-LAMMPS run. Installs Debian's lammps when lmp is missing, checks the
# magpile binary, moves into $OUT, prints the machine line, and defines cpu_of (CPU seconds, user + sys, of a
# command, beside its own wall-clock report). One thread / one rank throughout.
MAGPILE="$BUILD/magpile"
PY=/usr/bin/python3
IO="$ROOT/bench/lammps_io.py"
export OMP_NUM_THREADS=1

if ! command -v lmp > /dev/null; then
  echo "lmp not found: installing Debian's lammps" >&2
  apt-get install -y lammps > /dev/null || { apt-get update > /dev/null && apt-get install -y lammps > /dev/null; }
fi
[ -x "$MAGPILE" ] || { echo "no $MAGPILE: cmake --build $BUILD --target magpile" >&2; exit 2; }
mkdir -p "$OUT"
cd "$OUT"
echo "# $(date -u +%FT%TZ) $(uname -n), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"

cpu_of() { /usr/bin/time -f '%U %S' -o cpu.txt "$@" > /dev/null; awk '{print $1 + $2}' cpu.txt; }
