#!/usr/bin/env bash
# The study runner's contract: a bad study is refused before anything runs; a second runner on the same folder is refused while the
# first runs; SIGTERM to the runner stops its runs (they write checkpoints), leaves no run behind, exits
# 128 + 15 saying how to resume; the same command then resumes and completes the study.
set -u
bin=$(realpath "$1")
work=$(mktemp -d); trap 'pkill -TERM -f "$work" 2>/dev/null; rm -rf "$work"' EXIT
passed=0; failed=0
ok() { if eval "$1"; then passed=$((passed+1)); else failed=$((failed+1)); echo "FAIL: $2"; fi; }
cat > "$work/slow.toml" <<'TOML'
[study]
name = "slow"
command = ["dem", "run"]
[set]
"container.length" = 10e-3
"time.duration" = 3.0
"insert.interval" = 1000
"checkpoint.every" = 20000
[sweep]
"magnet.R" = [0, 2]
TOML
# A bad study is refused before anything runs or is written: a sweep value out of range, an unknown key in
# [fast], a run command magpile does not have.
bad() {  # name, sed expression on the study, expected message
  sed "$2" "$work/slow.toml" > "$work/$1.toml"
  "$bin" study run "$work/$1.toml" --no-plot --out "$work/bad_$1" > /dev/null 2> "$work/$1.err"
  local rc=$?
  ok "[ $rc -eq 2 ]" "$1: exit 2 (got $rc)"
  ok "grep -q \"$3\" \"$work/$1.err\"" "$1: the message names it: $(cat "$work/$1.err")"
  ok "[ ! -e \"$work/bad_$1\" ]" "$1: nothing written"
}
bad negative_R 's/"magnet.R" = \[0, 2\]/"magnet.R" = [0, -1]/' "magnet.R"
bad fast_typo 's/^\[sweep\]$/[fast]\nsweeps = {}\n[sweep]/' "unknown key 'sweeps' in \[fast\]"
bad frob 's/command = \["dem", "run"\]/command = ["frob"]/' "is not a magpile command"
run() { exec "$bin" study run "$work/slow.toml" --jobs 2 --no-plot --json --out "$work/out" --ledger "$work/ledger"; }
run > "$work/first.json" 2> "$work/first.err" &
runner=$!
# Wait until both runs are going (their logs show progress).
for _ in $(seq 1 100); do
  [ -s "$work/out/slow/magnet.R_0.log" ] && [ -s "$work/out/slow/magnet.R_2.log" ] && break
  sleep 0.1
done
# A second runner on the same folder: refused, nothing run.
(run > /dev/null 2> "$work/second.err")
rc=$?
ok '[ $rc -eq 2 ]' "a second study run on the same folder exits 2 (got $rc)"
ok 'grep -q "in use by another study run" "$work/second.err"' "it says the folder is in use: $(cat "$work/second.err")"
sleep 1
kill -TERM $runner
wait $runner
rc=$?
ok '[ $rc -eq 143 ]' "the runner exits 128 + SIGTERM (got $rc)"
ok 'grep -q "stopped by signal 15" "$work/first.err"' "it says it was stopped and how to resume: $(tail -2 "$work/first.err")"
sleep 0.5
ok '! pgrep -f "$work/out/slow" > /dev/null' "no run is left behind"
ok '[ ! -e "$work/out/slow/magnet.R_0.h5" ] || [ ! -e "$work/out/slow/magnet.R_2.h5" ]' "the stopped runs did not complete"
# Each run was passed the signal once and wrote its state at the stop (a second signal means "stop at once").
for r in magnet.R_0 magnet.R_2; do
  [ -e "$work/out/slow/$r.h5" ] && continue
  ok 'grep -q "its state is in the checkpoint" "$work/out/slow/$r.log"' "$r wrote its checkpoint at the stop: $(tail -c 300 "$work/out/slow/$r.log")"
done
(run > "$work/third.json" 2> "$work/third.err")
rc=$?
ok '[ $rc -eq 0 ]' "the same command completes the study (exit $rc): $(tail -3 "$work/third.err")"
ok '[ -e "$work/out/slow/magnet.R_0.h5" ] && [ -e "$work/out/slow/magnet.R_2.h5" ]' "both runs are complete"
ok 'grep -q "\"resumed\":\[\"magnet" "$work/third.json"' "the stopped runs continued from their checkpoints: $(head -c 300 "$work/third.json")"
ok '[ $(ls "$work/ledger/slow" | wc -l) -eq 2 ]' "both runs are in the ledger"
echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
