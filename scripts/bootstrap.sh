#!/usr/bin/env bash
# README command 1: install dependencies, configure a Release build, build, run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
mkdir -p out
# Its records go to a ledger of its own (out/ledger): the repository's results/ holds the campaigns.
./build/magpile study run studies/fig4_5_quick.toml --jobs "$(nproc)" --out out/studies --ledger out/ledger
