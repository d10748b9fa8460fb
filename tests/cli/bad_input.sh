#!/usr/bin/env bash
# Bad input that is not a bad scene: command-line values out of range, and
# scene paths that are a directory, missing, binary, huge or not a regular
# file. Each must exit 2 with a clear message, write nothing and not hang.
# Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@" in

# A scene whose clip is 12 frames long, its length set on line 2.
good=$scratch/in/good.toml
write_clip_scene "$good" 12 "32, 18" 1

# refused "what is expected in stderr" wingbeat-arguments...: expect_bad on wingbeat.
refused() {
  local expect=$1
  shift
  expect_bad "$expect" "$bin" "$@"
}

out=(--out "$work/x/frame.####.png")

# An output that is a pipe or device is refused, not replaced by the rename
# that puts a finished file in place (as root that once replaced /dev/null).
mkfifo "$scratch/in/pipe.csv"
refused "output '$scratch/in/pipe.csv' exists and is not a regular file" motion "$good" --csv "$scratch/in/pipe.csv"
[[ -p "$scratch/in/pipe.csv" ]] || fail "motion --csv replaced the FIFO it was given"
ln -s "$scratch/in/good.toml" "$scratch/in/link.png"
refused "exists and is not a regular file" still "$good" -o "$scratch/in/link.png" --layout strobe
[[ -L "$scratch/in/link.png" ]] || fail "still -o replaced the link it was given"

# Command-line values.
refused "frame 0 is outside the clip's frames 1-12" render "$good" --frames 0-500 "${out[@]}"
refused "the clip's length is set at $good:2:10" render "$good" --frames 0-500 "${out[@]}"
refused "frame 500 is outside the clip's frames 1-12" render "$good" --frames 1-500 "${out[@]}"
refused "frame 13 is outside the clip's frames 1-12" motion "$good" --frames 13 --csv "$work/x.csv"
refused '--frames: frame spec "ten"' render "$good" --frames ten "${out[@]}"
refused '--spp: expected 1-65536, got 0' render "$good" --spp 0 "${out[@]}"
refused '--spp: expected 1-65536, got 65537' render "$good" --spp 65537 "${out[@]}"
refused '--spp' render "$good" --spp many "${out[@]}"
refused '--resolution: each side must be 1-16384, got 0x10' render "$good" --resolution 0x10 "${out[@]}"
refused '--resolution: each side must be 1-16384, got 16385x10' render "$good" --resolution 16385x10 "${out[@]}"
refused '--resolution: each side must be 1-16384' render "$good" --resolution 99999999999x10 "${out[@]}"
refused "--resolution: expected WxH such as 1920x1080, got '1920'" render "$good" --resolution 1920 "${out[@]}"
refused "--resolution: expected WxH" render "$good" --resolution 10x10x10 "${out[@]}"
refused "--out: unknown image format '$work/x/frame.####.gif'" render "$good" --out "$work/x/frame.####.gif"
refused "--out: unknown image format" render "$good" --out "$work/x/"
refused '--threads: expected 0-1024, got -1' render "$good" --threads -1 "${out[@]}"
refused '--seed: expected 0-4294967295, got -1' render "$good" --seed -1 "${out[@]}"
refused "--isa: expected sse2, sse4.2, avx, avx2 or avx512, got 'neon'" render "$good" --isa neon "${out[@]}"
refused "--bird: no bird named or numbered 'nobody'" motion "$good" --bird nobody --plot "$work/p.png"
refused "--plot: expected a .png file" motion "$good" --plot "$work/p.jpg"
refused "--layout" still "$good" -o "$work/s.png" --layout grid
refused "-o: unknown image format" still "$good" -o "$work/s.gif"
refused "error" render "$good" --no-such-flag "${out[@]}"
refused "error" fly "$good"
refused "error" render

# Scene paths that are not scene files, for both commands.
mkdir -p "$scratch/in/folder.toml"
printf '\177ELF\2\1\1\0\0\0\0\0' >"$scratch/in/binary.toml"
printf '[[bird]]\nname = "caf\351"\n' >"$scratch/in/latin1.toml"
mkfifo "$scratch/in/fifo.toml"
# Generated here rather than committed: 5 MiB of comment lines.
head -c $((5 << 20)) /dev/zero | tr '\0' '#' >"$scratch/in/huge.toml"
for command in render motion; do
  if [[ $command == render ]]; then extra=("${out[@]}"); else extra=(--csv "$work/x.csv"); fi
  refused "$scratch/in/folder.toml: error: is a directory, not a scene file" \
    $command "$scratch/in/folder.toml" "${extra[@]}"
  refused "$scratch/in/missing.toml: error: no such file" $command "$scratch/in/missing.toml" "${extra[@]}"
  refused "$scratch/in/binary.toml: error: not a text file: contains a NUL byte at offset 7 (line 1)" \
    $command "$scratch/in/binary.toml" "${extra[@]}"
  refused "$scratch/in/latin1.toml: error: not valid UTF-8: byte 0xe9 at offset 20 (line 2)" \
    $command "$scratch/in/latin1.toml" "${extra[@]}"
  refused "$scratch/in/huge.toml: error: larger than 4 MiB (5242880 bytes); not a scene" \
    $command "$scratch/in/huge.toml" "${extra[@]}"
  refused "$scratch/in/fifo.toml: error: not a regular file" $command "$scratch/in/fifo.toml" "${extra[@]}"
  refused "/dev/zero: error: not a regular file" $command /dev/zero "${extra[@]}"
  refused "/dev/null: error: not a regular file" $command /dev/null "${extra[@]}"
done
# An unreadable file: root reads anything, so only when not root.
if [[ $(id -u) != 0 ]]; then
  cp "$good" "$scratch/in/secret.toml"
  chmod 000 "$scratch/in/secret.toml"
  refused "$scratch/in/secret.toml: error: cannot be read" render "$scratch/in/secret.toml" "${out[@]}"
else
  echo "bad_input: running as root; the unreadable-file case is left to non-root runs"
fi

finish bad_input
