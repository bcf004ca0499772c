#!/usr/bin/env bash
# What a run leaves when the disk, a signal or another run gets in its way. A write the disk refuses
# (file-size limit, full disk) is exit 3 naming the file and the reason, with no file or temporary
# left; SIGTERM, SIGINT and SIGHUP stop a pile with a checkpoint that resumes, exit 128 + the signal;
# a second run writing the same output is refused while the first runs, and a killed run's lock and
# temporaries do not get in the way of the next.
set -u
set -m  # background runs in their own process groups: a non-interactive shell would have them ignore SIGINT
bin=$(realpath "$1")
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
cd "$work"
fails=0
pass=0
fail() { echo "FAIL: $*"; fails=$((fails+1)); }
ok() { pass=$((pass+1)); }
# check "what" CONDITION...: one assertion.
check() { local what=$1; shift; if "$@"; then ok; else fail "$what"; fi; }
only_files() {  # only_files NAME...: the folder holds exactly these files
  local want have
  want=$(printf '%s\n' "$@" | LC_ALL=C sort | sed '/^$/d'); have=$(ls -A | LC_ALL=C sort)
  [ "$want" = "$have" ] || { echo "  folder holds: $(echo $have)"; return 1; }
}
wait_for() {  # wait_for FILE: until it exists (a run has started), at most 60 s
  for _ in $(seq 600); do [ -e "$1" ] && return 0; sleep 0.1; done; return 1
}
pile=(pile -q --set container.length=8e-3 --set insert.interval=600 --set observables.skip_left=1
      --set observables.skip_right=1 --set observables.wait_for_outflow=false)

# ---- a file-size limit: exit 3 naming the limit, nothing left; below one block, refused before the run
err=$( (ulimit -f 64; exec "$bin" "${pile[@]}" --set time.duration=0.2 --out big.h5) 2>&1 >/dev/null); rc=$?
check "ulimit -f 64: exit 3 (got $rc: $err)" [ "$rc" -eq 3 ]
check "ulimit -f 64: names the file and the limit: $err" grep -q "cannot write 'big.h5': file too large (the file-size limit, ulimit -f, is 65536 bytes)" <<<"$err"
check "ulimit -f 64: no file or temporary left" only_files
err=$( (ulimit -f 2; exec "$bin" "${pile[@]}" --set time.duration=0.2 --out big.h5) 2>&1 >/dev/null); rc=$?
check "ulimit -f 2: refused before the run, exit 2 (got $rc: $err)" [ "$rc" -eq 2 ]
check "ulimit -f 2: says why: $err" grep -q "cannot write in '.': file too large" <<<"$err"
err=$( (ulimit -f 64; exec "$bin" slip -q --set continuum.t_end=0.01 --out s.h5) 2>&1 >/dev/null); rc=$?
check "slip under ulimit -f 64: MPI starts, the write fails with exit 3 (got $rc: $err)" [ "$rc" -eq 3 ]
check "slip under ulimit -f 64: says why: $err" grep -q "cannot write 's.h5': file too large" <<<"$err"
check "slip under ulimit -f 64: no file left" only_files
err=$( (ulimit -f 2; exec "$bin" slip --set continuum.t_end=0.01 --out s.h5) 2>&1 >/dev/null); rc=$?
check "slip under ulimit -f 2: exit 2 before MPI starts (got $rc: $err)" [ "$rc" -eq 2 ]
check "slip under ulimit -f 2: no file left" only_files

# ---- a full disk (MAGPILE_TEST_DISK_FULL_AFTER: a file's write fails with ENOSPC after that many bytes)
err=$(MAGPILE_TEST_DISK_FULL_AFTER=1000 "$bin" "${pile[@]}" --set time.duration=0.2 --out full.h5 2>&1 >/dev/null); rc=$?
check "a disk with less than a block free: refused before the run, exit 2 (got $rc: $err)" [ "$rc" -eq 2 ]
check "... says why: $err" grep -q "cannot write in '.': no space left on device" <<<"$err"
err=$(MAGPILE_TEST_DISK_FULL_AFTER=20000 "$bin" "${pile[@]}" --set time.duration=0.2 --out full.h5 2>&1 >/dev/null); rc=$?
check "full disk, pile: exit 3 (got $rc: $err)" [ "$rc" -eq 3 ]
check "full disk, pile: says so: $err" grep -q "cannot write 'full.h5': no space left on device (after 20000 of" <<<"$err"
check "full disk, pile: no file or temporary left" only_files
err=$(MAGPILE_TEST_DISK_FULL_AFTER=5000 "$bin" continuum failure --output f.h5 2>&1 >/dev/null); rc=$?
check "full disk, continuum failure: exit 3 (got $rc: $err)" [ "$rc" -eq 3 ]
check "full disk, continuum failure: says so: $err" grep -q "cannot write 'f.h5': no space left on device" <<<"$err"
check "full disk, continuum failure: nothing left" only_files
err=$(MAGPILE_TEST_DISK_FULL_AFTER=5000 "$bin" lattice --geometry halfspace --output l.h5 2>&1 >/dev/null); rc=$?
check "full disk, lattice: exit 3 (got $rc)" [ "$rc" -eq 3 ]
check "full disk, lattice: nothing left" only_files

# ---- signals: a checkpoint, the way to resume, exit 128 + N; the resumed run completes
for sig in TERM INT HUP; do
  rm -f ./*
  "$bin" "${pile[@]}" --set time.duration=60 --out run.h5 2> run.err &
  pid=$!
  wait_for run.h5.lock && sleep 1
  kill -"$sig" "$pid"
  wait "$pid"; rc=$?
  n=$(kill -l "$sig")
  check "SIG$sig: exit 128 + $n (got $rc: $(cat run.err))" [ "$rc" -eq $((128 + n)) ]
  check "SIG$sig: says how to resume: $(cat run.err)" grep -q "resume with: magpile pile --resume run.h5.ckpt.h5 --out run.h5" run.err
  check "SIG$sig: the checkpoint and nothing else (no result, lock or temporary)" only_files run.h5.ckpt.h5 run.err
done
# The checkpoint is this run's: starting it afresh would throw it away, so that needs --force.
err=$("$bin" "${pile[@]}" --set time.duration=60 --out run.h5 2>&1 >/dev/null); rc=$?
check "a fresh start over an unfinished run's checkpoint: exit 2 (got $rc)" [ "$rc" -eq 2 ]
check "... names the checkpoint and --resume: $err" grep -q "checkpoint 'run.h5.ckpt.h5' holds an unfinished run with these parameters; continue it with --resume" <<<"$err"
# A resumed run may lengthen the run, not change it.
err=$("$bin" pile -q --resume run.h5.ckpt.h5 --set magnet.R=5 --out run.h5 2>&1 >/dev/null); rc=$?
check "resume with another magnet.R: exit 2 (got $rc)" [ "$rc" -eq 2 ]
check "... says what would change: $err" grep -q "set magnet.R=5 would change the run (the checkpoint has magnet.R = 0)" <<<"$err"
t=$(sed -n 's/.*(t = \([0-9.]*\) s).*/\1/p' run.err | head -1)
end=$(/usr/bin/python3 -c "print(round($t + 0.01, 6))")
out=$("$bin" pile -q --resume run.h5.ckpt.h5 --set time.duration="$end" --out run.h5 --json 2>run.err); rc=$?
check "the resumed run completes (rc $rc: $(cat run.err))" [ "$rc" -eq 0 ]
check "... to the new end ($end s): $out" /usr/bin/python3 -c "import json,sys; j=json.loads(sys.argv[1]); assert abs(j['time_s'] - $end) < 1e-9" "$out"
check "... and writes its result" only_files run.h5 run.h5.ckpt.h5 run.err

# ---- two runs, one output: the second is refused while the first runs
rm -f ./*
"$bin" "${pile[@]}" --set time.duration=60 --out same.h5 2>/dev/null &
first=$!
wait_for same.h5.lock
err=$("$bin" "${pile[@]}" --set time.duration=0.01 --out same.h5 2>&1 >/dev/null); rc=$?
check "a second writer of the same output: exit 2 (got $rc: $err)" [ "$rc" -eq 2 ]
check "... names the other run: $err" grep -q "'same.h5' is being written by another magpile run (pid $first)" <<<"$err"
# Killed outright (no checkpoint, no cleanup), it leaves its lock file; the lock itself died with it.
sleep 0.5
kill -KILL "$first"; wait "$first" 2>/dev/null
check "SIGKILL leaves the lock file" [ -e same.h5.lock ]
dead=$(sh -c 'echo $$')  # a pid that has exited
printf 'half a file' > "same.h5.tmp-$dead"
printf 'half a checkpoint' > "same.h5.ckpt.h5.tmp-$dead"
err=$("$bin" "${pile[@]}" --set time.duration=0.01 --out same.h5 2>&1 >/dev/null); rc=$?
check "after a killed run, the next one runs (rc $rc: $err)" [ "$rc" -eq 0 ]
check "... and leaves only its result (the killed run's lock and temporaries are gone)" only_files same.h5

# A run killed after its last checkpoint (written at its final step) resumes: it only writes its output, the same
# pile. Its step times dt is the duration only up to rounding (60000 x 5e-6 s = 0.30000000000000004 s).
mkdir last && cd last
"$bin" dem run -q --set container.length=10e-3 --set time.duration=0.3 --set insert.interval=1000 \
  --set checkpoint.every=20000 --out a.h5 > /dev/null 2>&1
rc=0; err=$("$bin" dem run -q --resume a.h5.ckpt.h5 --output b.h5 2>&1 > /dev/null) || rc=$?
check "a checkpoint of the final step resumes (rc $rc: $err)" [ "$rc" -eq 0 ]
check "... to the same pile" h5diff -q -d 0 a.h5 b.h5 /final/x
cd ..

echo "$pass passed, $fails failed"
[ "$fails" -eq 0 ]
