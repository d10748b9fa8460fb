# Sourced first by the shell tests (tests/cli, tests/farm) and the farm bench
# (tools/slurm/bench.sh): what each of them set up the same way, written once.
lib_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$lib_dir/report.sh"

# fresh_scratch DIR [SUB...]: DIR emptied and made, with its sub-folders.
fresh_scratch() {
  local dir=$1
  shift
  rm -rf "$dir"
  mkdir -p "$dir"
  local sub
  for sub in "$@"; do mkdir -p "$dir/$sub"; done
}

# need_tool NAME: a real-tool test fails without its tool, it never skips.
need_tool() {
  command -v "$1" >/dev/null || fail "$1 is not installed: run tools/install-deps.sh"
}

# write_clip_scene FILE FRAMES "W, H" SPP [SPEED [CAMERA_POSITION CAMERA_LOOK_AT]]:
# the one-bird test clip (an S-shaped 30 m route) the shell tests render; an
# empty SPEED keeps the species' cruise speed, no camera the default framing.
write_clip_scene() {
  local file=$1 frames=$2 resolution=$3 spp=$4 speed=${5:-} position=${6:-} look_at=${7:-}
  {
    printf '[clip]\nframes = %s\n' "$frames"
    printf '[[bird]]\nroute = [[0, 2, 0], [10, 10, 0], [20, 10, 0], [30, 2, 0]]\n'
    [[ -n $speed ]] && printf 'speed = %s\n' "$speed"
    [[ -n $position ]] && printf '[camera]\nposition = [%s]\nlook_at = [%s]\n' "$position" "$look_at"
    printf '[render]\nresolution = [%s]\nspp = %s\n' "$resolution" "$spp"
  } >"$file"
}

# write_flapping_scene FILE NAME CAMERA_POSITION SPP: the user's bird NAME
# (mesh NAME.glb, a pigeon's flight) flapping in place at 4 Hz at [0, 3, 0],
# 24 fps, so frames 1 and 4 are half a beat apart; a fixed camera at
# CAMERA_POSITION looking at it; no ground (only the bird's pixels carry
# sampling noise), 320×180, no motion blur. The Blender bird tests use it.
write_flapping_scene() {
  cat >"$1" <<TOML
[clip]
fps = 24
frames = 24
[[bird]]
name = "$2"
species = "pigeon"
mesh = "$2.glb"
frequency = 4
position = [0, 3, 0]
mode = "level"
[camera]
mode = "fixed"
position = [$3]
look_at = [0, 3, 0]
fov = 40
[ground]
kind = "none"
[render]
resolution = [320, 180]
spp = $4
shutter = 0
TOML
}

# start_cluster DIR CPUS: this machine's one-node Slurm (tools/slurm/cluster.sh)
# in DIR, stopped on exit and on INT/TERM/HUP; its environment exported here.
start_cluster() {
  cluster=$(realpath "$lib_dir/../../../tools/slurm/cluster.sh")
  trap '"$cluster" stop "'"$1"'"' EXIT
  trap 'exit 130' INT TERM HUP  # so that the EXIT trap runs on these too
  local env
  env=$("$cluster" start "$1" "$2") || return 1
  eval "$env"
}
