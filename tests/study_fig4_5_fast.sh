#!/usr/bin/env bash
# The realisation ensemble end to end (fig4_5's fast mode: base piles, continued points, ledger records,
# ensemble table), and the regression check of decay lengths and angles a user runs after changing the
# model: `magpile results check` against the stored fast references in tests/reference/ledger-fast
# (made by `magpile study run studies/fig4_5.toml --fast --ledger tests/reference/ledger-fast`, seeds 1-4).
# A rerun with new seeds (101-104) must pass; the same study with frictionless grains (friction.mu 0.5 -> 0)
# must fail.
set -u
bin=$(realpath "$1"); src=$(realpath "$2")
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
passed=0; failed=0
ok() { if eval "$1"; then passed=$((passed+1)); else failed=$((failed+1)); echo "FAIL: $2"; fi; }

# New seeds: the same study with [set] sim.seed = 101 (the seeds are seed0 + k).
sed 's/^\[set\]$/[set]\n"sim.seed" = 101/' "$src/studies/fig4_5.toml" > "$work/fig4_5.toml"
cp "$src/studies/plot_ensemble.py" "$src/studies/plot_common.py" "$src/studies/plot_study.py" "$src/studies/plot_paired.py" "$work/" 2>/dev/null
"$bin" study run "$work/fig4_5.toml" --fast --jobs 2 --no-plot --out "$work/new" --json > "$work/new.json" 2> "$work/new.err"
ok '[ $? -eq 0 ]' "study run (new seeds) exited 0: $(tail -3 "$work/new.err")"
ok '[ $(ls "$work/new/fig4_5-fast/ledger/fig4_5" | wc -l) -eq 12 ]' "12 records (4 base piles + 2 points x 4 realisations)"
ok 'grep -q "\"seed\": 101" "$work/new/fig4_5-fast/ledger/fig4_5/base.r0.json"' "realisation 0 has seed 101"
"$bin" results check fig4_5 --fast --studies "$src/studies" --ledger "$src/tests/reference/ledger-fast" \
  --candidate "$work/new/fig4_5-fast/ledger" > "$work/check_new.txt" 2>&1
rc=$?
ok '[ $rc -eq 0 ]' "results check passes on new seeds (exit $rc): $(cat "$work/check_new.txt")"

# A deliberately changed law: frictionless grains.
sed 's/^\[set\]$/[set]\n"sim.seed" = 201\n"friction.mu" = 0.0/' "$src/studies/fig4_5.toml" > "$work/changed.toml"
"$bin" study run "$work/changed.toml" --fast --jobs 2 --no-plot --out "$work/changed" --json > /dev/null 2> "$work/changed.err"
ok '[ $? -eq 0 ]' "study run (changed law) exited 0"
"$bin" results check fig4_5 --fast --studies "$src/studies" --ledger "$src/tests/reference/ledger-fast" \
  --candidate "$work/changed/fig4_5-fast/ledger" > "$work/check_changed.txt" 2>&1
rc=$?
ok '[ $rc -eq 1 ]' "results check fails on the changed law (exit $rc): $(cat "$work/check_changed.txt")"
ok 'grep -q FAIL "$work/check_changed.txt"' "the failing rows are marked FAIL"
# --only grows only the base piles its selected points continue (fig4_6_9 has one base per contact law).
"$bin" study run "$src/studies/fig4_6_9.toml" --fast --only contact.normal=linear --no-plot --out "$work/only" --json \
  > "$work/only.json" 2> "$work/only.err"
ok '[ $? -eq 0 ]' "study run --only exited 0: $(tail -3 "$work/only.err")"
ok '[ "$(ls "$work/only/fig4_6_9-fast" | grep -c "^base_.*\.h5$")" -eq 2 ]' "--only contact.normal=linear grew 2 base piles: $(ls "$work/only/fig4_6_9-fast" | grep '^base_.*h5$' | tr '\n' ' ')"
ok '[ ! -e "$work/only/fig4_6_9-fast/base_contact.normal_hertz.r0.h5" ]' "no base pile of the unselected law"
echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
