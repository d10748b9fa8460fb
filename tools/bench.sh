#!/usr/bin/env bash
# Installs what is missing, builds wingbeat in Release and runs its
# benchmark (docs/performance.md): the default clip's frame against Embree's
# own limit, flock updates of 1/100/1000 birds, motion alone, thread scaling
# and the 1000-bird flock's peak memory at 1920x1080. The table goes to the
# terminal, the same numbers to out/bench.json. Extra arguments go to
# `wingbeat bench` (e.g. --threads 1, --isa avx2, another scene).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
mkdir -p out
./build/wingbeat bench --json out/bench.json "$@"
