#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then what a user of the installed tree does: a project outside
# magpile (tests/consumer) finds the libraries with find_package(magpile), builds and runs against them; the
# installed CLI, run from another folder, finds its installed study files.
# Usage: install_consumer.sh BUILD_DIR SOURCE_DIR [CMAKE [PYTHON]]
set -u
build=$(realpath "$1")
src=$(realpath "$2")
cmake=${3:-cmake}
py=${4:-python3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
fail() { echo "FAIL: $*"; exit 1; }

"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log" 2>&1 \
  || { tail -20 "$work/install.log"; fail "cmake --install exited non-zero"; }
for f in bin/magpile share/magpile/studies/quick_paired.toml share/magpile/studies/plot_study.py \
         share/magpile/studies/fig4_5_quick.toml share/magpile/studies/piles/fig4_5_base.r0.h5 \
         share/magpile/studies/plot_paired.py share/magpile/python/magpile_reader/__init__.py \
         include/magpile/core/params.hpp include/magpile/particles/lattice_sums.hpp; do
  [ -f "$prefix/$f" ] || fail "not installed: $f"
done
config=$(ls "$prefix"/lib*/cmake/magpile/magpileConfig.cmake 2>/dev/null | head -1)
[ -n "$config" ] || fail "no lib*/cmake/magpile/magpileConfig.cmake installed"
# The generated provenance header stays private to the build.
[ ! -e "$prefix/include/magpile/magpile_git.hpp" ] && ! grep -rq magpile_git "$prefix/include" \
  || fail "an installed header refers to the build's magpile_git.hpp"

"$cmake" -S "$src/tests/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  > "$work/configure.log" 2>&1 || { tail -30 "$work/configure.log"; fail "the consumer project did not configure"; }
"$cmake" --build "$work/consumer" -j2 > "$work/build.log" 2>&1 \
  || { tail -30 "$work/build.log"; fail "the consumer project did not build"; }
"$work/consumer/consumer" || fail "the consumer's checks against the thesis failed"

# The installed CLI from a folder with no studies/: the installed study files, named by the installed path.
mkdir "$work/elsewhere" && cd "$work/elsewhere" || fail "cannot make a working folder"
"$prefix/bin/magpile" study list --json > list.json 2> list.err || { cat list.err; fail "installed study list exited non-zero"; }
grep -q "\"file\":\"$prefix/share/magpile/studies/quick_paired.toml\"" list.json \
  || { head -c 600 list.json; fail "study list did not list the installed study files"; }
# A study named as the docs name it (studies/X.toml) is read from there too: the bad --only below is refused
# only after the study file has been read.
"$prefix/bin/magpile" study run studies/quick_paired.toml --only bad > /dev/null 2> run.err
[ $? -eq 2 ] && grep -q -- "--only 'bad'" run.err || { cat run.err; fail "study run studies/quick_paired.toml did not find the installed file"; }
# The installed Python reader imports from its documented place, outside the source tree.
PYTHONPATH="$prefix/share/magpile/python" "$py" -c "import magpile_reader, sys
sys.exit(0 if magpile_reader.__file__.startswith('$prefix/') else 1)" || fail "the installed magpile_reader does not import"
echo "install_consumer: installed tree, find_package consumer and installed CLI all pass"
