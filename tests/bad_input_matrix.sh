#!/usr/bin/env bash
# Bad input, case by case: each exits 2 before any work, names the field or file and the value, and
# leaves the folder as it found it (no output, no temporary, no lock). Exit 3 only for a run that failed.
set -u
bin=$(realpath "$1")
py=/usr/bin/python3
work=$(mktemp -d)
trap 'chmod -R u+w "$work" 2>/dev/null; rm -rf "$work"' EXIT
cd "$work"
fails=0
pass=0
listing() { find . -mindepth 1 | LC_ALL=C sort; }
fail() { echo "FAIL: $*"; fails=$((fails+1)); }

# expect WANT_RC "pattern in stderr" args...: the exit code, the message, and no file created or changed.
expect() {
  local want=$1 pat=$2; shift 2
  local before after err rc sums_before sums_after
  before=$(listing); sums_before=$(find . -type f -exec md5sum {} + 2>/dev/null | LC_ALL=C sort)
  err=$(timeout 120 "$bin" "$@" 2>&1 >/dev/null); rc=$?
  after=$(listing); sums_after=$(find . -type f -exec md5sum {} + 2>/dev/null | LC_ALL=C sort)
  if [ "$rc" -ne "$want" ]; then fail "magpile $* -> rc=$rc (want $want): $err"; return; fi
  if ! grep -q -- "$pat" <<<"$err"; then fail "magpile $* -> message lacks '$pat': $err"; return; fi
  if [ "$before" != "$after" ]; then fail "magpile $* left files: $(diff <(echo "$before") <(echo "$after") | grep '^[<>]' | tr '\n' ' ')"; return; fi
  if [ "$sums_before" != "$sums_after" ]; then fail "magpile $* changed a file"; return; fi
  pass=$((pass+1))
}

# ---- inputs: one small pile (its run file feeds analyze, fit and couple), a folder, a read-only folder
small=(--set container.length=12e-3 --set insert.interval=600 --set time.duration=1.5 --set observables.skip_left=2
       --set observables.skip_right=1 --set observables.profile_every=400)
"$bin" pile -q "${small[@]}" --out run.h5 > /dev/null 2>pile.err || { echo "FAIL: the input pile did not run: $(cat pile.err)"; exit 1; }
rm -f run.h5.ckpt.h5 pile.err
mkdir folder
printf 'not hdf5\n' > text.h5
# A copy of the run with the group structures of its second half broken (a bad sector, a half-copied file).
"$py" - <<'PY'
b = bytearray(open("run.h5", "rb").read())
n = 0
for sig in (b"SNOD", b"TREE", b"HEAP"):
    at = b.find(sig, len(b) // 3)
    while at >= 0:
        b[at:at + 4] = b"XXXX"; n += 1
        at = b.find(sig, at + 4)
assert n > 0
open("corrupt.h5", "wb").write(bytes(b))
PY

# ---- subcommands, config files
expect 2 "unknown subcommand 'frob' of 'magpile dem'; valid: run" dem frob
expect 2 "unknown subcommand 'frob' of 'magpile continuum'" continuum frob
expect 2 "config file 'folder' is a folder" params --config folder
expect 2 "config file 'folder' is a folder" pile --config folder --out x.h5
expect 2 "config file 'folder' is a folder" slip --config folder
# MAGPILE_SIMD names a dispatch target: a bad one is an input error before any work.
MAGPILE_SIMD=avx9000 expect 2 "MAGPILE_SIMD = 'avx9000': not a SIMD target" pile --out x.h5
expect 2 "cannot read config file" pile --config missing.toml --out x.h5

# ---- time step: refused up front with the limit (Hertz: Rayleigh time; linear: contact time)
expect 2 "time.dt = 0.01 s is above the stable limit 1.69e-05 s" pile --set time.dt=1e-2 --out x.h5
expect 2 "time.dt = 1 s is above the stable limit" dem run --set time.dt=1 --out x.h5
expect 2 "pi sqrt(m\*/k)" pile --preset 3d --set container.width=2.4e-3 --set time.dt=2e-5 --out x.h5
expect 2 "time.dt = 0.0001 s" dem settle --set time.dt=1e-4 -o x.h5
expect 2 "time.dt" couple alongside --mu 0.4 --set time.dt=1e-2 -o x.h5

# ---- outputs: a folder, a missing folder, a place nobody may write, an existing result, the input itself
expect 2 "'folder' is a folder" pile --out folder
expect 2 "folder 'nowhere' does not exist" pile --out nowhere/x.h5
expect 2 "cannot create files in '/sys'" pile --out /sys/magpile-test.h5
expect 2 "'run.h5' exists; pass --force" pile --out run.h5
expect 2 "'run.h5' exists; pass --force" slip --out run.h5
expect 2 "'folder' is a folder" slip --out folder
expect 2 "'run.h5' exists; pass --force" continuum failure --output run.h5
expect 2 "'run.h5' exists; pass --force" lattice --geometry halfspace --output run.h5
expect 2 "'run.h5' exists; pass --force" dem settle -o run.h5
expect 2 "is the input file" fit run.h5 --model exp --write run.h5 --force
expect 2 "--write 'text.h5' exists; pass --force" fit run.h5 --model exp --write text.h5
expect 2 "--write 'text.h5' exists; pass --force" fit-line --R 0,1,2 --alpha 20,21,22 --write text.h5
expect 2 "'text.h5' exists; pass --force" couple paired run.h5 -o text.h5
expect 2 "is the input file" dem forces -i run.h5 -o run.h5 --force
if [ "$(id -u)" != 0 ]; then  # root writes through permissions; /sys above stands in for it
  mkdir locked; chmod 555 locked
  expect 2 "cannot create files in 'locked': permission denied" pile --out locked/x.h5
  chmod 755 locked; rmdir locked
fi

# ---- resume
expect 2 "--resume and --initial exclude each other" pile --resume run.h5 --initial run.h5 --out x.h5
expect 2 "not a DEM checkpoint" pile --resume run.h5 --out x.h5
expect 2 "does not exist" pile --resume missing.ckpt.h5 --out x.h5

# ---- files that are not what they claim
expect 2 "does not exist" analyze missing.h5
expect 2 "is a folder, not an HDF5 file" analyze folder
expect 2 "is not a readable HDF5 file" analyze text.h5
expect 2 "corrupt" analyze corrupt.h5
expect 2 "corrupt" fit corrupt.h5 --model exp
expect 2 "corrupt" couple paired corrupt.h5 run.h5 -o paired.h5
expect 2 "--max-depth must be a positive" analyze run.h5 --max-depth nan
expect 2 "--drop-threshold must be in (0, 45] deg, got -1" analyze run.h5 --drop-threshold -1
expect 2 "--drop-smooth must be in (0, 10] s, got 0" analyze run.h5 --drop-smooth 0

# ---- couple paired: tolerances and runs
expect 2 "is 'run.h5' again; each DEM run counts once" couple paired run.h5 run.h5 -o paired.h5
expect 2 "is 'run.h5' again" couple paired run.h5 ./run.h5 -o paired.h5
expect 2 "--alpha-tol must be a finite number >= 0, got nan" couple paired run.h5 --alpha-tol nan -o paired.h5
expect 2 "--lambda-tol must be a finite number >= 0, got -1" couple paired run.h5 --lambda-tol -1 -o paired.h5
expect 2 "--slope-tol must be a finite number >= 0, got inf" couple paired run.h5 --slope-tol inf -o paired.h5
expect 2 "--excess-angle must be in (0, 45\] deg, got nan" couple paired run.h5 --excess-angle nan -o paired.h5
expect 2 "--excess-angle must be in (0, 45\] deg, got -1" couple paired run.h5 --excess-angle -1 -o paired.h5
expect 2 "--R-min must be finite" couple paired run.h5 --R-min nan -o paired.h5

# ---- lattice, cohesion
expect 2 "--rings 100000000: a hexagon layer of that many rings needs" lattice --geometry hexagon --rings 100000000
expect 2 "at most 3861 rings" lattice --geometry hexagon --rings 100000000
expect 2 "--rings 100000000" lattice --geometry radial --rings 100000000
expect 2 "--height must be a positive number of diameters, got nan" lattice --geometry halfspace --height nan
expect 2 "--height must be a positive number of diameters, got nan" lattice --geometry rod --height nan
expect 2 "--density must be a positive finite number, got 0" cohesion --material bismuth --diameter 70e-6 --field 7 --density 0
expect 2 "--chi must be a finite, non-zero susceptibility, got 0" cohesion --material bismuth --diameter 70e-6 --field 7 --chi 0

# ---- continuum
expect 2 "continuum.modulus" slip --set continuum.modulus=1e12

# ---- the continuum's prediction from the results ledger (the repository's)
repo=$(cd "$(dirname "$0")/.." && pwd)
mkdir emptyledger
touch exists.json
led=(--ledger "$repo/results" --studies "$repo/studies")
expect 2 "no study file" results predict nosuch "${led[@]}"
expect 2 "\-\-A: Value 0 not in range" results predict fig4_5 "${led[@]}" --A 0
expect 2 "the ledger 'emptyledger' has no records of study fig4_5" results predict fig4_5 --ledger emptyledger --studies "$repo/studies"
expect 2 "-o exists.json exists" results predict fig4_5 "${led[@]}" -o exists.json
expect 2 "is a static bed (dem bed): the continuum forecasts piles" results predict fig4_22_23 "${led[@]}"
expect 2 "no R sweep of study feed_r0 can be predicted; insert.interval = 1000: predict: no point with magnet.R > 0" results predict feed_r0 "${led[@]}"
rmdir emptyledger
rm exists.json

# ---- a run that fails is exit 3, with the step and the grain, and leaves no result
expect 3 "blow-up at step" pile -q --set contact.E=2e3 --set container.length=8e-3 --set time.duration=0.5 --set insert.interval=600 --out soft.h5
expect 3 "raise contact.E if the contacts are too soft" pile -q --set contact.E=2e3 --set container.length=8e-3 --set time.duration=0.5 --set insert.interval=600 --out soft.h5

echo "$pass passed, $fails failed"
[ "$fails" -eq 0 ]
