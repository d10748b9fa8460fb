#!/usr/bin/env bash
# Blender (Debian's, headless) imports the export: at 5 frames of 3 scenes
# every part's world position and rotation in Blender match wingbeat's own
# forward kinematics (`wingbeat motion --parts`) within 1e-4 m and 0.05°.
# Label real_tool: never skipped. Arguments: binary, source dir, scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@"
need_tool blender

frames=1,9,17,25,31
summary=()
for name in fig5_2_natural flock turntable_sparrow; do
  scene=$src/scenes/$name.toml
  "$bin" export "$scene" -o "$scratch/$name.glb" || fail "export of $name failed"
  "$bin" motion "$scene" --parts "$scratch/$name.csv" --frames "$frames" ||
    fail "motion --parts of $name failed"
  fps=$(sed -n 's/^fps *= *\([0-9.]*\).*/\1/p' "$scene" | head -n 1)
  timeout 300 blender -b --factory-startup -noaudio --python-exit-code 1 \
    -P "$src/tests/gltf/blender_pose_check.py" -- "$scratch/$name.glb" "$scratch/$name.csv" "${fps:-24}" \
    >"$scratch/$name.log" 2>&1 || fail "$name: Blender's check failed: $(tail -n 3 "$scratch/$name.log")"
  line=$(grep '^blender-agreement:' "$scratch/$name.log")
  [[ -n $line ]] || fail "$name: no agreement line from Blender"
  echo "$name: $line"
  summary+=("$name ${line#blender-agreement: }")
done
finish gltf_blender "$(IFS=';'; echo "${summary[*]}")"
