#!/usr/bin/env bash
# Regenerates the reference images in tests/references/ from the current
# build, then lists what changed: each changed reference is a changed file
# for review. A reference whose pixels did not change is left as it is.
#
#   tools/update-references.sh              every scene and still reference
#   tools/update-references.sh fig5_1       those whose name matches a regex
#   WINGBEAT_REFERENCE_VARIANT=arm64 tools/update-references.sh
#                                           write alternates NAME-arm64.png for
#                                           a platform whose renders differ
#
# The same as `WINGBEAT_UPDATE_REFERENCES=1 ctest -R '^reference\.(scene|still)\.'`
# in a configured build folder ($WINGBEAT_BUILD_DIR, default build/).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${WINGBEAT_BUILD_DIR:-build}
filter=${1:-.}
[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake -S . -B "$build" >/dev/null  # picks up new scenes and stills
cmake --build "$build" -j "$(nproc)" --target wingbeat
# What each test said (updated, unchanged, or why it failed), without
# ctest's own chatter.
WINGBEAT_UPDATE_REFERENCES=1 ctest --test-dir "$build" -V -j "$(nproc)" \
  -R "^reference\.(scene|still)\..*(${filter})" |
  sed -n '/^[0-9]*: \(Test command\|Working Directory\|Test timeout\|Environment\)/d;
          s/^[0-9]*: //p; /% tests passed/p'
echo
echo "References changed (review, then commit):"
git status --short --untracked-files=all -- tests/references | grep '\.png$' || echo "  none"
