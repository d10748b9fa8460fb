#!/usr/bin/env bash
# A bird modelled in Blender (tests/gltf/make_blender_bird.py, headless) flies
# in a scene as `mesh = "kite.glb"`: the render shows it flapping (frames at
# opposite wing phases differ), the export of that scene validates clean, and
# Blender, importing that export, poses every part where wingbeat does
# (1e-4 m, 0.05°). Label real_tool: never skipped. Arguments: binary, source
# dir, scratch dir.
set -uo pipefail
bin=$1 src=$2 scratch=$3
rm -rf "$scratch"
mkdir -p "$scratch/out"
source "$(dirname "$0")/lib/report.sh"
cd "$scratch" || exit 1
command -v blender >/dev/null || fail "blender is not installed: run tools/install-deps.sh"
timeout 300 blender -b --factory-startup -noaudio --python-exit-code 1 \
  -P "$src/tests/gltf/make_blender_bird.py" -- "$scratch/kite.glb" >make.log 2>&1 ||
  fail "Blender could not make the bird: $(tail -n 3 make.log)"

# A 4 Hz beat at 24 fps: frames 1 and 4 are half a beat apart.
cat >kite.toml <<'TOML'
[clip]
fps = 24
frames = 24
[[bird]]
name = "kite"
species = "pigeon"
mesh = "kite.glb"
frequency = 4
speed = 8
route = [[0, 3, 0], [5, 4, 0], [10, 4, 0], [15, 3, 0]]
[camera]
mode = "follow"
offset = [0, 0.6, 2.5]
fov = 40
[render]
resolution = [320, 180]
spp = 4
TOML
"$bin" render kite.toml --frames 1,4 --out "$scratch/out/kite.####.png" --quiet 2>render.err ||
  fail "render of the Blender bird failed: $(cat render.err)"
[[ -s render.err ]] && fail "warnings for a clean Blender bird: $(cat render.err)"
"$bin" compare out/kite.0001.png out/kite.0004.png --fail 0.05 --failpercent 0.5 >flap.txt
rc=$?
((rc == 2)) || fail "frames 1 and 4 do not differ: the wings do not move? $(cat flap.txt)"
moved=$(grep -E 'over 0.05 \(--fail\)' flap.txt | sed 's/^ *//')

"$bin" export kite.toml -o kite_flight.glb || fail "export of the Blender bird's flight failed"
node "$src/tools/node/validate-gltf.mjs" kite_flight.glb >validate.txt 2>&1 ||
  fail "validator: $(cat validate.txt)"
"$bin" motion kite.toml --parts parts.csv --frames 1,4,9,16,24 || fail "motion --parts failed"
timeout 300 blender -b --factory-startup -noaudio --python-exit-code 1 \
  -P "$src/tests/gltf/blender_pose_check.py" -- kite_flight.glb parts.csv 24 >pose.log 2>&1 ||
  fail "Blender's pose check failed: $(grep -E 'agreement|differs|Error' pose.log | head -n 3)"
agreement=$(grep '^blender-agreement:' pose.log)
finish gltf_blender_bird "flap: $moved; ${agreement#blender-agreement: }"
