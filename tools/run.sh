#!/usr/bin/env bash
# Installs what is missing, builds wingbeat and runs its main job: the
# Fig. 5.2 flight (rises to the right, then descends) rendered into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
./build/wingbeat render scenes/fig5_2_natural.toml "$@"
