# Sourced first by the shell tests (tests/cli, tests/farm) and the farm bench
# (tools/slurm/bench.sh): what each of them set up the same way, written once.
lib_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$lib_dir/report.sh"

# cli_test BIN SRC SCRATCH [SUB...]: a tests/cli script's three arguments (the
# wingbeat binary, the source dir, a scratch dir) as absolute $bin, $src and
# $scratch; $scratch emptied and made with its sub-folders; $work the folder
# expect_bad watches.
cli_test() {
  bin=$(realpath "$1") src=$(realpath "$2") scratch=$(realpath -m "$3")
  work=$scratch/out
  shift 3
  fresh_scratch "$scratch" "$@"
}

# fresh_scratch DIR [SUB...]: DIR emptied and made, with its sub-folders.
fresh_scratch() {
  local dir=$1
  shift
  rm -rf "$dir"
  mkdir -p "$dir"
  local sub
  for sub in "$@"; do mkdir -p "$dir/$sub"; done
}

# need_tool NAME...: a real-tool test fails without its tools, it never skips.
need_tool() {
  local name
  for name in "$@"; do
    command -v "$name" >/dev/null || fail "$name is not installed: run tools/install-deps.sh"
  done
}

# expect_bad EXPECT COMMAND...: COMMAND, run with $work emptied, must exit 2
# with EXPECT in its stderr and write nothing into $work. `timeout`: a scene
# path such as a FIFO must be refused, not waited on. Leaves stderr in $err.
expect_bad() {
  local expect=$1
  shift
  rm -rf "$work"
  mkdir -p "$work"
  timeout 60 "$@" >"$scratch/stdout" 2>"$scratch/stderr"
  local rc=$? written
  err=$(<"$scratch/stderr")
  [[ $rc == 2 ]] || fail "$*: exit $rc, expected 2; stderr: $err"
  [[ "$err" == *"$expect"* ]] || fail "$*: stderr lacks '$expect'; it was: $err"
  written=$(find "$work" -mindepth 1 | head -n 5)
  [[ -z "$written" ]] || fail "$*: wrote $written"
}

# expect_bad_line EXPECT COMMAND...: expect_bad, and the message is one line.
expect_bad_line() {
  expect_bad "$@"
  [[ $(wc -l <"$scratch/stderr") -le 1 ]] || fail "${*:2}: more than one line: $err"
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
