#!/usr/bin/env bash
# The reference thresholds can fail: a committed reference against a render
# made differently, and against copies of itself spoiled on purpose, each
# gives the exit code it must.
#   can_fail.sh WINGBEAT SOURCE SCRATCH spp|seed|pixel|shift|size|channels|unreadable
set -uo pipefail
WINGBEAT=$1 SOURCE=$2 SCRATCH=$3 CASE=$4
# shellcheck source=lib.sh
. "$SOURCE/tests/references/lib.sh"
mkdir -p "$SCRATCH"
name=fig5_1_natural
reference="$REFERENCES/scene/$name.png"
[ -f "$reference" ] || { echo "FAILED: no reference $reference" >&2; exit 1; }
spoiled="$SCRATCH/$CASE.png"
rm -f "$spoiled"

case $CASE in
  # The render itself changed: one more sample per pixel, or another seed.
  spp) render_reference scene "$name" "$spoiled" "$(recorded_frame "$reference")" --spp 5 ;;
  seed) render_reference scene "$name" "$spoiled" "$(recorded_frame "$reference")" --seed 1 ;;
  # One pixel of the sky turned black: more than --hardfail, though a single
  # pixel is within --failpercent.
  pixel) oiiotool --pattern constant:color=0,0,0,1 1x1 4 -d uint8 "$reference" --paste +96+4 \
    -o "$spoiled" ;;
  # The whole picture one pixel to the right.
  shift) oiiotool "$reference" --cshift +1+0 -o "$spoiled" ;;
  size) oiiotool "$reference" --crop 191x108+0+0 --origin +0+0 --fullpixels -o "$spoiled" ;;
  channels) oiiotool "$reference" --ch R,G,B -o "$spoiled" ;;
  unreadable) head -c 300 "$reference" >"$spoiled" ;;
  *) echo "unknown case $CASE" >&2; exit 1 ;;
esac
[ -f "$spoiled" ] || { echo "FAILED: could not make the $CASE image" >&2; exit 1; }

declare -A expected=([spp]=2 [seed]=2 [pixel]=2 [shift]=2 [size]=3 [channels]=3 [unreadable]=4)
# shellcheck disable=SC2207
thresholds=($(threshold_args))
out=$("$WINGBEAT" compare "$reference" "$spoiled" "${thresholds[@]}" 2>&1)
rc=$?
echo "$out"
if [ "$rc" != "${expected[$CASE]}" ]; then
  echo "FAILED: $CASE gave exit code $rc, expected ${expected[$CASE]}" >&2
  exit 1
fi
# The single black pixel must fail by --hardfail, the rule that is for it.
if [ "$CASE" = pixel ] && ! grep -q 'over --hardfail' <<<"$out"; then
  echo "FAILED: the black pixel did not fail by --hardfail" >&2
  exit 1
fi
echo "$CASE: exit code $rc, as it must be"
