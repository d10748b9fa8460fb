#!/usr/bin/env bash
# Resource checks before the first frame: a render that needs more memory than
# there is, and an output folder that cannot be created or written, are
# refused with exit 2 before anything is rendered or written.
# Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@" in

scene=$scratch/in/scene.toml
write_clip_scene "$scene" 3 "32, 18" 1

# Memory: the limit is pinned so the test does not depend on the machine. Two
# films: the frame rendering (36 B a pixel) and the one its writer thread
# encodes (a PNG's holds its RGBA only, 16 B: 52 B x 16384^2 = 13.0 GiB).
expect_bad "not enough memory: rendering 16384x16384 frames needs about" \
  env WINGBEAT_MEMORY_LIMIT_MB=200 "$bin" render "$scene" --resolution 16384x16384 --out "$work/x/frame.####.png"
for part in "GiB" "film and AOVs 13.0 GiB" "PNG encoding" "scene" \
  "but only 200 MiB is available (WINGBEAT_MEMORY_LIMIT_MB)"; do
  [[ "$err" == *"$part"* ]] || fail "memory refusal lacks '$part': $err"
done

# EXR frames need more to encode than PNG, and the message says which.
expect_bad "EXR encoding" \
  env WINGBEAT_MEMORY_LIMIT_MB=200 "$bin" render "$scene" --resolution 4096x4096 --out "$work/x/frame.####.exr"

# The same small render fits under a realistic limit.
WINGBEAT_MEMORY_LIMIT_MB=4096 timeout 120 "$bin" render "$scene" --quiet --out "$work/x/frame.####.png" ||
  fail "32x18 under 4 GiB: exit $?"

expect_bad "WINGBEAT_MEMORY_LIMIT_MB: expected a whole number of MiB, got 'lots'" \
  env WINGBEAT_MEMORY_LIMIT_MB=lots "$bin" render "$scene" --out "$work/x/frame.####.png"

# An output folder that cannot be created: a file is where a folder must go.
rm -rf "$work" && mkdir -p "$work" && : >"$work/file"
timeout 120 "$bin" render "$scene" --out "$work/file/sub/frame.####.png" >/dev/null 2>"$scratch/stderr"
rc=$? err=$(<"$scratch/stderr")
[[ $rc == 2 && "$err" == *"output folder '$work/file/sub' cannot be created"* ]] ||
  fail "folder under a file: exit $rc: $err"
[[ $(find "$work" -mindepth 1 | wc -l) == 1 ]] || fail "folder under a file: wrote $(find "$work")"

# An output folder that exists but cannot be written: a read-only mount when
# this sandbox allows mounting, else /proc (where no file can be created).
ro=$scratch/ro
mkdir -p "$ro"
if mount -t tmpfs -o ro,size=64k tmpfs "$ro" 2>/dev/null; then
  timeout 120 "$bin" render "$scene" --out "$ro/frame.####.png" >/dev/null 2>"$scratch/stderr"
  rc=$? err=$(<"$scratch/stderr")
  [[ $rc == 2 && "$err" == *"output folder '$ro' is not writable: Read-only file system"* ]] ||
    fail "read-only folder: exit $rc: $err"
  umount "$ro"
else
  echo "preflight: cannot mount a tmpfs here; checking an unwritable folder in /proc instead"
  timeout 120 "$bin" render "$scene" --out "/proc/self/frame.####.png" >/dev/null 2>"$scratch/stderr"
  rc=$? err=$(<"$scratch/stderr")
  [[ $rc == 2 && "$err" == *"output folder '/proc/self' is not writable"* ]] ||
    fail "unwritable folder: exit $rc: $err"
fi

finish preflight
