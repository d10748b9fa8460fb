#!/usr/bin/env bash
# Installs, from Debian 12's repositories, every package wingbeat builds, tests
# or fuzzes with. Idempotent: packages already present are not touched, and
# `apt-get update` only runs when something is missing.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libembree-dev libopenimageio-dev openimageio-tools libglm-dev libtbb-dev
  libtomlplusplus-dev libcli11-dev libgtest-dev libgif-dev
  fonts-dejavu-core clang libclang-rt-14-dev
  slurmctld slurmd slurm-client munge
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
