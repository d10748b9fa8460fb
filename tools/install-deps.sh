#!/usr/bin/env bash
# Installs, from Debian 12's repositories, every package wingbeat builds, tests
# or fuzzes with. Idempotent: packages already present are not touched, and
# `apt-get update` only runs when something is missing.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libembree-dev libopenimageio-dev openimageio-tools libglm-dev libtbb-dev
  libtomlplusplus-dev libcli11-dev libgtest-dev libgif-dev libopencolorio-dev
  fonts-dejavu-core clang libclang-rt-14-dev
  slurmctld slurmd slurm-client munge
  libtinygltf-dev libmurmurhash-dev libhwy-dev
  blender python3-numpy chromium nodejs
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi

# Debian's nodejs comes without npm; a Node.js that brings its own npm must
# not get Debian's, which conflicts with it.
if ! command -v npm >/dev/null; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends npm
fi

# The outside tools of the glTF tests and the --html export (the Khronos
# validator, three.js), pinned by tools/node/package-lock.json; installed
# again only when the lock file is newer than what npm last installed.
node_dir="$(cd "$(dirname "$0")" && pwd)/node"
if [ ! -f "$node_dir/node_modules/.package-lock.json" ] ||
  [ "$node_dir/package-lock.json" -nt "$node_dir/node_modules/.package-lock.json" ]; then
  (cd "$node_dir" && npm ci --no-audit --no-fund)
fi
