#!/usr/bin/env bash
# `render --camera-track` writes a Nuke .chan file that Blender's own .chan
# importer (rotation order ZXY, Y up) turns into the camera each frame's EXR
# header names (worldToCamera): position within 1 mm, view and up axes within
# 0.01°, vertical field of view within 0.01°, on an orbiting camera.
# Label real_tool: never skipped. Arguments: binary, source dir, scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@"
need_tool blender oiiotool

frames=1-40x13
"$bin" render "$src/scenes/turntable_gull.toml" --out "$scratch/f.####.exr" --frames $frames \
  --resolution 32x18 --spp 1 --camera-track "$scratch/cam.chan" --quiet || fail "render failed"
# worldToCamera (row vectors): column j is the camera's x, y, z axis; the last
# row is −eye · axis. The eye is −(t0 x + t1 y + t2 z).
for exr in "$scratch"/f.*.exr; do
  f=$((10#$(basename "$exr" .exr | sed 's/^f\.//')))
  m=$(oiiotool --info -v "$exr" | sed -n 's/^ *worldToCamera: //p' | tr -d ',')
  [[ -n $m ]] || fail "$exr has no worldToCamera"
  vfov=$(awk -v f="$f" '$1 == f {print $8}' "$scratch/cam.chan")
  echo "$m" | awk -v f="$f" -v fov="$vfov" '{
    for (i = 1; i <= 16; ++i) a[i - 1] = $i
    for (k = 0; k < 3; ++k) p[k] = -(a[12] * a[4 * k] + a[13] * a[4 * k + 1] + a[14] * a[4 * k + 2])
    printf "%d %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %s\n", f, p[0], p[1], p[2],
      a[2], a[6], a[10], a[1], a[5], a[9], fov }'
done >"$scratch/expected.txt"
[[ $(wc -l <"$scratch/expected.txt") -ge 2 ]] || fail "too few frames rendered"
timeout 300 blender -b --factory-startup -noaudio --python-exit-code 1 \
  -P "$src/tests/compositing/blender_chan.py" -- "$scratch/cam.chan" "$scratch/expected.txt" \
  >"$scratch/blender.log" 2>&1 ||
  fail "Blender's camera is not wingbeat's: $(grep -E 'blender-chan|Error' "$scratch/blender.log" | tail -n 3)"
line=$(grep '^blender-chan:' "$scratch/blender.log")
[[ -n $line ]] || fail "no result line from Blender"
echo "$line"
finish camera_track_blender "${line#blender-chan: }"
