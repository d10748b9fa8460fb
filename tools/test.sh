#!/usr/bin/env bash
# Installs what is missing, builds wingbeat twice (Release, and with
# AddressSanitizer + UndefinedBehaviorSanitizer) and runs every test of both
# through CTest; then fuzzes the scene parser for a bounded time.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
jobs=$(nproc)

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"

cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWINGBEAT_SANITIZE=ON
cmake --build build-asan -j "$jobs"
# tests/lsan.supp: leaks inside libraries (each with its reason), not ours.
# Tests labelled real_tool drive outside programs (Blender, Slurm, the glTF
# validator, Chromium): they check wingbeat's files, not its memory, and run
# once, under the Release build above; so do `large` ones (the 100 000-bird
# murmuration), which would take the sanitizers far too long.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp \
  ctest --test-dir build-asan --output-on-failure -j "$jobs" -LE 'real_tool|large'

if [ -f tests/fuzz/run.sh ]; then
  bash tests/fuzz/run.sh "${WINGBEAT_FUZZ_SECONDS:-60}"
fi
