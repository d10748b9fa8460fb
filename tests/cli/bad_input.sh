#!/usr/bin/env bash
# Bad input that is not a bad scene: command-line values out of range, and
# scene paths that are a directory, missing, binary, huge or not a regular
# file. Each must exit 2 with a clear message, write nothing and not hang.
# Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
bin=$1 scratch=$3  # $2, the source dir, is not needed
source "$(dirname "$0")/lib/setup.sh"
fresh_scratch "$scratch" in
work=$scratch/out

# A scene whose clip is 12 frames long, its length set on line 2.
good=$scratch/in/good.toml
write_clip_scene "$good" 12 "32, 18" 1

# expect_bad "what is expected in stderr" wingbeat-arguments...
expect_bad() {
  local expect=$1
  shift
  rm -rf "$work"
  mkdir -p "$work"
  # `timeout`: a scene path such as a FIFO must be refused, not waited on.
  timeout 60 "$bin" "$@" >"$scratch/stdout" 2>"$scratch/stderr"
  local rc=$?
  local err
  err=$(<"$scratch/stderr")
  [[ $rc == 2 ]] || fail "wingbeat $*: exit $rc, expected 2; stderr: $err"
  [[ "$err" == *"$expect"* ]] || fail "wingbeat $*: stderr lacks '$expect'; it was: $err"
  local written
  written=$(find "$work" -mindepth 1 | head -n 5)
  [[ -z "$written" ]] || fail "wingbeat $*: wrote $written"
}

out=(--out "$work/x/frame.####.png")

# An output that is a pipe or device is refused, not replaced by the rename
# that puts a finished file in place (as root that once replaced /dev/null).
mkfifo "$scratch/in/pipe.csv"
expect_bad "output '$scratch/in/pipe.csv' exists and is not a regular file" motion "$good" --csv "$scratch/in/pipe.csv"
[[ -p "$scratch/in/pipe.csv" ]] || fail "motion --csv replaced the FIFO it was given"
ln -s "$scratch/in/good.toml" "$scratch/in/link.png"
expect_bad "exists and is not a regular file" still "$good" -o "$scratch/in/link.png" --layout strobe
[[ -L "$scratch/in/link.png" ]] || fail "still -o replaced the link it was given"

# Command-line values.
expect_bad "frame 0 is outside the clip's frames 1-12" render "$good" --frames 0-500 "${out[@]}"
expect_bad "the clip's length is set at $good:2:10" render "$good" --frames 0-500 "${out[@]}"
expect_bad "frame 500 is outside the clip's frames 1-12" render "$good" --frames 1-500 "${out[@]}"
expect_bad "frame 13 is outside the clip's frames 1-12" motion "$good" --frames 13 --csv "$work/x.csv"
expect_bad '--frames: frame spec "ten"' render "$good" --frames ten "${out[@]}"
expect_bad '--spp: expected 1-65536, got 0' render "$good" --spp 0 "${out[@]}"
expect_bad '--spp: expected 1-65536, got 65537' render "$good" --spp 65537 "${out[@]}"
expect_bad '--spp' render "$good" --spp many "${out[@]}"
expect_bad '--resolution: each side must be 1-16384, got 0x10' render "$good" --resolution 0x10 "${out[@]}"
expect_bad '--resolution: each side must be 1-16384, got 16385x10' render "$good" --resolution 16385x10 "${out[@]}"
expect_bad '--resolution: each side must be 1-16384' render "$good" --resolution 99999999999x10 "${out[@]}"
expect_bad "--resolution: expected WxH such as 1920x1080, got '1920'" render "$good" --resolution 1920 "${out[@]}"
expect_bad "--resolution: expected WxH" render "$good" --resolution 10x10x10 "${out[@]}"
expect_bad "--out: unknown image format '$work/x/frame.####.gif'" render "$good" --out "$work/x/frame.####.gif"
expect_bad "--out: unknown image format" render "$good" --out "$work/x/"
expect_bad '--threads: expected 0-1024, got -1' render "$good" --threads -1 "${out[@]}"
expect_bad '--seed: expected 0-4294967295, got -1' render "$good" --seed -1 "${out[@]}"
expect_bad "--isa: expected sse2, sse4.2, avx, avx2 or avx512, got 'neon'" render "$good" --isa neon "${out[@]}"
expect_bad "--bird: no bird named or numbered 'nobody'" motion "$good" --bird nobody --plot "$work/p.png"
expect_bad "--plot: expected a .png file" motion "$good" --plot "$work/p.jpg"
expect_bad "--layout" still "$good" -o "$work/s.png" --layout grid
expect_bad "-o: unknown image format" still "$good" -o "$work/s.gif"
expect_bad "error" render "$good" --no-such-flag "${out[@]}"
expect_bad "error" fly "$good"
expect_bad "error" render

# Scene paths that are not scene files, for both commands.
mkdir -p "$scratch/in/folder.toml"
printf '\177ELF\2\1\1\0\0\0\0\0' >"$scratch/in/binary.toml"
printf '[[bird]]\nname = "caf\351"\n' >"$scratch/in/latin1.toml"
mkfifo "$scratch/in/fifo.toml"
# Generated here rather than committed: 5 MiB of comment lines.
head -c $((5 << 20)) /dev/zero | tr '\0' '#' >"$scratch/in/huge.toml"
for command in render motion; do
  if [[ $command == render ]]; then extra=("${out[@]}"); else extra=(--csv "$work/x.csv"); fi
  expect_bad "$scratch/in/folder.toml: error: is a directory, not a scene file" \
    $command "$scratch/in/folder.toml" "${extra[@]}"
  expect_bad "$scratch/in/missing.toml: error: no such file" $command "$scratch/in/missing.toml" "${extra[@]}"
  expect_bad "$scratch/in/binary.toml: error: not a text file: contains a NUL byte at offset 7 (line 1)" \
    $command "$scratch/in/binary.toml" "${extra[@]}"
  expect_bad "$scratch/in/latin1.toml: error: not valid UTF-8: byte 0xe9 at offset 20 (line 2)" \
    $command "$scratch/in/latin1.toml" "${extra[@]}"
  expect_bad "$scratch/in/huge.toml: error: larger than 4 MiB (5242880 bytes); not a scene" \
    $command "$scratch/in/huge.toml" "${extra[@]}"
  expect_bad "$scratch/in/fifo.toml: error: not a regular file" $command "$scratch/in/fifo.toml" "${extra[@]}"
  expect_bad "/dev/zero: error: not a regular file" $command /dev/zero "${extra[@]}"
  expect_bad "/dev/null: error: not a regular file" $command /dev/null "${extra[@]}"
done
# An unreadable file: root reads anything, so only when not root.
if [[ $(id -u) != 0 ]]; then
  cp "$good" "$scratch/in/secret.toml"
  chmod 000 "$scratch/in/secret.toml"
  expect_bad "$scratch/in/secret.toml: error: cannot be read" render "$scratch/in/secret.toml" "${out[@]}"
else
  echo "bad_input: running as root; the unreadable-file case is left to non-root runs"
fi

finish bad_input
