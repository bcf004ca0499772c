#!/usr/bin/env bash
# A study under mpirun: the ranks share the runs, rank 0 alone holds the folder lock and reports, so
# stdout is one JSON object that names the job's size.
set -euo pipefail
exe=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
mpirun --allow-run-as-root --oversubscribe -n 2 "$exe" study run "$src/studies/quick_paired.toml" --fast --jobs 1 --out o \
  --no-plot --json > out.json 2> err.txt
/usr/bin/python3 - <<'PY'
import json
s = open("out.json").read()
obj, end = json.JSONDecoder().raw_decode(s)
assert s[end:].strip() == "", "more than one JSON object on stdout"
assert obj["mpi"] == {"rank": 0, "size": 2}, obj.get("mpi")
assert obj["failed"] == [], obj["failed"]
PY
grep -q "rank 1 ran" err.txt || { echo "rank 1 did not say what it did"; cat err.txt; exit 1; }
echo "study under mpirun: one JSON object, rank 0 reports"
