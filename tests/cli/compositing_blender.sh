#!/usr/bin/env bash
# Blender (Debian's, headless) loads a wingbeat frame's EXR into its
# compositor; its Cryptomatte node picks the bird by name and the hand wings
# by part name, and each matte agrees with wingbeat's own (the bird's alpha;
# the CryptoMaterial ranks decoded with the manifest's IDs) at IoU ≥ 0.98.
# docs/compositing.md's Blender node setup runs on the frame as printed.
# Label real_tool: never skipped. Arguments: binary, source dir, scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@"
need_tool blender oiiotool

w=320 h=180
frame=$scratch/f.0012.exr
"$bin" render "$src/tests/compositing/turn.toml" --resolution ${w}x$h --out "$scratch/f.####.exr" --frames 12 --quiet ||
  fail "render failed"
# wingbeat's own masks, as plain images Blender reads without its multilayer path.
oiiotool "$frame" --ch R=A,G=A,B=A -d float -o "$scratch/alpha.exr" || fail "alpha"
ranks=()
for layer in 00 01 02; do
  for pair in "R G" "B A"; do
    set -- $pair
    out=$scratch/rank_${layer}_$1.exr
    oiiotool "$frame" --ch "R=CryptoMaterial$layer.$1,G=CryptoMaterial$layer.$2,B=0" -d float \
      -o "$out" || fail "rank $layer $1"
    ranks+=("$out")
  done
done
timeout 300 blender -b --factory-startup -noaudio --python-exit-code 1 \
  -P "$src/tests/compositing/blender_cryptomatte.py" -- "$frame" $w $h gull_a "$scratch/alpha.exr" \
  "${ranks[@]}" "$scratch" 0.98 >"$scratch/blender.log" 2>&1 ||
  fail "Blender's mattes disagree: $(grep -E 'blender-cryptomatte|Error' "$scratch/blender.log" | tail -n 3)"
# docs/compositing.md's node setup, as printed, runs on the frame.
awk '/^# blender -b --factory-startup -P comp.py/{f=1} f&&/^```/{exit} f' "$src/docs/compositing.md" \
  >"$scratch/comp.py"
printf 'scene.render.engine = "BLENDER_WORKBENCH"\nscene.render.resolution_x, scene.render.resolution_y = %s, %s\nscene.render.filepath = "%s"\nbpy.ops.render.render(write_still=True)\n' \
  $w $h "$scratch/comp_out.png" >>"$scratch/comp.py"
[[ $(wc -l <"$scratch/comp.py") -gt 10 ]] || fail "no node setup found in docs/compositing.md"
timeout 300 blender -b --factory-startup -noaudio --python-exit-code 1 -P "$scratch/comp.py" -- "$frame" \
  >"$scratch/comp.log" 2>&1 && [[ -s $scratch/comp_out.png ]] ||
  fail "docs/compositing.md's node setup fails: $(grep -E 'Error' "$scratch/comp.log" | tail -n 2)"
line=$(grep '^blender-cryptomatte:' "$scratch/blender.log")
[[ -n $line ]] || fail "no result line from Blender"
echo "$line"
finish compositing_blender "${line#blender-cryptomatte: }"
