#!/usr/bin/env bash
# A full disk or a failed write: exit 1, a message naming the frame and the
# path, no truncated frame and no temporary file left; the frames written
# before it stay whole. The disk is a 200 KiB tmpfs when this machine lets us
# mount one; a file-size limit (`ulimit -f`, RLIMIT_FSIZE, whose SIGXFSZ
# wingbeat ignores so that the write fails with EFBIG) is tested always.
# Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@"
cd "$scratch" || exit 1

# PNG frames of about 60-90 KB: a 200 KiB disk holds two or three of them.
write_clip_scene clip.toml 6 "320, 180" 2 12
timeout 600 "$bin" render clip.toml --quiet --out ref/frame.####.png || fail "the reference render failed"

# check_failed_write DIR LOG REASON: exit 1 (in $rc), the failing frame named
# with its path and REASON, earlier frames whole, nothing else left.
check_failed_write() {
  local dir=$1 log=$2 reason=$3 err
  err=$(<"$log")
  [[ $rc == 1 ]] || fail "$reason: exit $rc, expected 1: $err"
  local frame
  frame=$(sed -E -n 's/.*error: frame ([0-9]+): cannot write .*/\1/p' "$log" | head -n1)
  if [[ -z $frame ]]; then
    fail "$reason: the message does not name a frame: $err"
    return
  fi
  local path
  path=$(printf '%s/frame.%04d.png' "$dir" "$frame")
  [[ "$err" == *"error: frame $frame: cannot write $path"*"$reason"* ]] ||
    fail "$reason: the message does not name $path and '$reason': $err"
  echo "$reason: $(grep 'error:' "$log")"
  local f
  for f in "$dir"/* "$dir"/.[!.]*; do
    [[ -e $f ]] || continue
    local name
    name=$(basename "$f")
    if [[ $name == .* ]]; then
      fail "$reason: left $name behind"
    elif ((10#${name:6:4} >= frame)); then
      fail "$reason: $name exists, though frame $frame failed"
    else
      cmp -s "$f" "ref/$name" || fail "$reason: $name is not the whole frame"
    fi
  done
}

disk=$scratch/disk
mkdir -p "$disk"
if mount -t tmpfs -o size=200k tmpfs "$disk" 2>/dev/null; then
  timeout 600 "$bin" render clip.toml --quiet --out "$disk/frame.####.png" 2>full.log
  rc=$?
  check_failed_write "$disk" full.log "No space left on device"
  umount "$disk"
else
  echo "full_disk: cannot mount a tmpfs here (not root, or no CAP_SYS_ADMIN); only the file-size limit is tested"
fi

# A file-size limit of 20 KiB: every frame is larger, so frame 1 fails.
(
  ulimit -f 20
  exec timeout 600 "$bin" render clip.toml --quiet --out limited/frame.####.png 2>limited.log
)
rc=$?
check_failed_write limited limited.log "File too large"

finish full_disk
