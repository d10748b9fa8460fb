#!/usr/bin/env bash
# A bird modelled in Blender (tests/gltf/make_blender_bird.py, headless) flies
# in a scene as `mesh = "kite.glb"`: the render shows it flapping (frames at
# opposite wing phases differ), the export of that scene validates clean, and
# Blender, importing that export, poses every part where wingbeat does
# (1e-4 m, 0.05°). Label real_tool: never skipped. Arguments: binary, source
# dir, scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@" out
cd "$scratch" || exit 1
need_tool blender
timeout 300 blender -b --factory-startup -noaudio --python-exit-code 1 \
  -P "$src/tests/gltf/make_blender_bird.py" -- "$scratch/kite.glb" >make.log 2>&1 ||
  fail "Blender could not make the bird: $(tail -n 3 make.log)"

# Flapping in place, facing a fixed camera: frames 1 and 4 are half a beat
# apart. Frozen at one phase, the same two frames match, so what differs is
# the wing beat.
write_flapping_scene kite.toml kite "0, 3.4, 3" 4
sed 's/^mode = "level"/mode = "level"\nfreeze_phase = 30/' kite.toml >frozen.toml
"$bin" render kite.toml --frames 1,4 --out "$scratch/out/kite.####.png" --quiet 2>render.err ||
  fail "render of the Blender bird failed: $(cat render.err)"
[[ -s render.err ]] && fail "warnings for a clean Blender bird: $(cat render.err)"
"$bin" render frozen.toml --frames 1,4 --out "$scratch/out/frozen.####.png" --quiet ||
  fail "render of the frozen Blender bird failed"
# A pixel "moves" when a channel changes by more than 0.2: more than the
# sampling noise of 4 spp on the bird, far less than wing against sky.
"$bin" compare out/kite.0001.png out/kite.0004.png --fail 0.2 --failpercent 0.3 >flap.txt
rc=$?
((rc == 2)) || fail "frames 1 and 4 do not differ in 0.3% of the pixels: the wings do not move? $(cat flap.txt)"
moved=$(grep -E 'over 0.2 \(--fail\)' flap.txt | sed 's/^ *//')
"$bin" compare out/frozen.0001.png out/frozen.0004.png --fail 0.2 --failpercent 0.1 >frozen.txt
(($? <= 1)) || fail "frozen at one phase, frames 1 and 4 differ: $(cat frozen.txt)"
still=$(grep -E 'over 0.2 \(--fail\)' frozen.txt | sed 's/^ *//')

"$bin" export kite.toml -o kite_flight.glb || fail "export of the Blender bird's flight failed"
node "$src/tools/node/validate-gltf.mjs" kite_flight.glb >validate.txt 2>&1 ||
  fail "validator: $(cat validate.txt)"
"$bin" motion kite.toml --parts parts.csv --frames 1,4,9,16,24 || fail "motion --parts failed"
timeout 300 blender -b --factory-startup -noaudio --python-exit-code 1 \
  -P "$src/tests/gltf/blender_pose_check.py" -- kite_flight.glb parts.csv 24 >pose.log 2>&1 ||
  fail "Blender's pose check failed: $(grep -E 'agreement|differs|Error' pose.log | head -n 3)"
agreement=$(grep '^blender-agreement:' pose.log)
finish gltf_blender_bird "flapping: $moved; frozen: $still; ${agreement#blender-agreement: }"
