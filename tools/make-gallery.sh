#!/usr/bin/env bash
# Re-makes the README's gallery (docs/gallery/*.png) with the commands the
# README shows. Run after tools/run.sh (or any Release build in build/).
set -euo pipefail
cd "$(dirname "$0")/.."
W=${WINGBEAT:-./build/wingbeat}
G=docs/gallery
mkdir -p "$G"
run() { echo "+ $*" >&2; "$@"; }
run $W render scenes/fig5_2_natural.toml --frames 50 --out $G/fig5_2_frame.####.png --quiet
mv $G/fig5_2_frame.0050.png $G/fig5_2_frame.png
run $W motion scenes/fig5_2_natural.toml --plot $G/fig5_2_curves.png
run $W still scenes/fig4_3.toml -o $G/fig4_3_strobe.png --layout strobe --count 6 --resolution 800x450
run $W still scenes/fig5_1_natural.toml -o $G/fig5_1_sheet.png --layout sheet --count 8 --resolution 240x135
run $W still scenes/fig5_2_paper.toml scenes/fig5_2_natural.toml -o $G/fig5_2_paper_vs_natural.png --layout compare --panel strobe --count 9 --resolution 640x240 --columns 1
run $W still scenes/fig5_3_natural.toml -o $G/fig5_3_strobe.png --layout strobe --count 9 --resolution 800x340
run $W still scenes/gull_flapglide.toml -o $G/gull_flapglide_strobe.png --layout strobe --count 14 --resolution 1400x420
run $W still scenes/sparrow_bounding.toml -o $G/sparrow_bounding_strobe.png --layout strobe --count 14 --resolution 1400x420
run $W still scenes/albatross_soaring.toml -o $G/albatross_soaring_strobe.png --layout strobe --count 14 --resolution 1200x675
run $W still scenes/takeoff_landing.toml -o $G/takeoff_landing_strobe.png --layout strobe --count 16 --resolution 1200x600
run $W still scenes/turntable_buzzard.toml -o $G/turntable_buzzard_sheet.png --layout sheet --count 6 --resolution 240x135
run $W still scenes/lineup.toml -o $G/lineup.png --layout strobe --count 1 --resolution 800x333
run $W still scenes/keyframe_vs_generated.toml -o $G/keyframe_vs_generated.png --layout compare --panel strobe --count 6 --resolution 400x225
run $W still scenes/paper_vs_natural.toml -o $G/paper_vs_natural.png --layout compare --panel strobe --count 6 --resolution 400x225
run $W still scenes/flock.toml -o $G/flock.png --layout strobe --count 1 --resolution 800x450
run $W render scenes/turntable_gull.toml --frames 1-48x2 --resolution 240x135 --spp 8 --out /tmp/wingbeat-gallery/tt.####.png --preview $G/turntable_gull.gif --quiet
run $W still scenes/flock_1000.toml -o $G/flock_1000.png --layout strobe --count 1 --resolution 960x540
run $W render scenes/flock_turn.toml --frames 1-96x2 --resolution 480x270 --spp 8 --out /tmp/wingbeat-gallery/ft.####.png --preview $G/flock_turn.gif --quiet
# glTF (docs/gltf.md): the same frame 50 played by the exported three.js page
# in headless Chromium, and a bird modelled in Blender flying in wingbeat.
mkdir -p /tmp/wingbeat-gallery
run $W export scenes/fig5_2_natural.toml --html /tmp/wingbeat-gallery/fig5_2.html
run chromium --headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update \
  --disable-sync --no-first-run --user-data-dir="$(mktemp -d)" --enable-unsafe-swiftshader --hide-scrollbars \
  --virtual-time-budget=20000 --screenshot=$G/fig5_2_web.png --window-size=960,540 \
  "file:///tmp/wingbeat-gallery/fig5_2.html#t=2.041667&noui"
run blender -b --factory-startup -noaudio --python-exit-code 1 -P tests/gltf/make_blender_bird.py -- \
  /tmp/wingbeat-gallery/kite.glb >/dev/null
{
  cat tests/gltf/kite_bird.toml
  printf 'speed = 8\nroute = [[0, 3, 0], [5, 4.5, 2], [10, 4.5, 2], [15, 3, 0]]\n[render]\ndraw_route = true\n'
} >/tmp/wingbeat-gallery/kite.toml
run $W still /tmp/wingbeat-gallery/kite.toml -o $G/blender_bird_strobe.png --layout strobe --count 7 --resolution 800x340
# Props and Blender: scenes/pigeon_tower.toml's frame 71 by wingbeat beside its
# export rendered by Blender (Cycles on the CPU, tools/gallery/blender_render.py)
# through the exported camera at the same time, 70/24 s.
run $W render scenes/pigeon_tower.toml --frames 71 --resolution 480x270 \
  --out /tmp/wingbeat-gallery/pt.####.png --quiet
run $W export scenes/pigeon_tower.toml -o /tmp/wingbeat-gallery/pigeon_tower.glb
run blender -b --factory-startup -noaudio --python-exit-code 1 -P tools/gallery/blender_render.py -- \
  /tmp/wingbeat-gallery/pigeon_tower.glb 2.9166667 24 480 270 32 /tmp/wingbeat-gallery/pt_blender.png >/dev/null
run oiiotool /tmp/wingbeat-gallery/pt.0071.png /tmp/wingbeat-gallery/pt_blender.png --mosaic 2x1 \
  -o $G/pigeon_tower_blender.png
# A skinned bird made in Blender (tests/gltf/make_blender_skinned_bird.py: one
# mesh, an armature named by the rig, smooth weights at shoulders and wrists)
# flying in wingbeat at a downstroke (left), beside wingbeat's export of that
# flight (the bird written back as a skin with the file's weights) rendered
# by Blender's Cycles, whose armature deforms the mesh itself (right).
run blender -b --factory-startup -noaudio --python-exit-code 1 -P tests/gltf/make_blender_skinned_bird.py -- \
  /tmp/wingbeat-gallery/hawk.glb >/dev/null
cat >/tmp/wingbeat-gallery/hawk.toml <<'TOML'
[clip]
fps = 24
frames = 24
[[bird]]
name = "hawk"
species = "pigeon"
mesh = "hawk.glb"
frequency = 4
position = [0, 3, 0]
heading = 30
mode = "level"
[camera]
mode = "fixed"
position = [1.0, 3.55, 1.5]
look_at = [0, 3.05, 0]
fov = 40
[render]
shutter = 0   # Blender's render of the export is not motion-blurred
TOML
run $W render /tmp/wingbeat-gallery/hawk.toml --frames 3 --resolution 480x270 --spp 32 \
  --out /tmp/wingbeat-gallery/hawk.####.png --quiet
run $W export /tmp/wingbeat-gallery/hawk.toml -o /tmp/wingbeat-gallery/hawk_flight.glb
run blender -b --factory-startup -noaudio --python-exit-code 1 -P tools/gallery/blender_render.py -- \
  /tmp/wingbeat-gallery/hawk_flight.glb 0.0833333 24 480 270 32 /tmp/wingbeat-gallery/hawk_blender.png >/dev/null
run oiiotool /tmp/wingbeat-gallery/hawk.0003.png /tmp/wingbeat-gallery/hawk_blender.png --mosaic 2x1 \
  -o $G/blender_skinned_bird.png
