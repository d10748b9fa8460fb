#!/usr/bin/env bash
# Blender (Debian's, headless) imports the export: at 5 frames of 3 scenes
# every part's world position and rotation in Blender match wingbeat's own
# forward kinematics (`wingbeat motion --parts`) within 1e-4 m and 0.05°.
# Also a flock split into animations (--birds-per-animation 5: flock's 12
# birds in 3, as the murmuration's 100 000 are in 100): with docs/gltf.md's
# lines for that every part matches too; without them Blender plays only the
# first animation and the check sees the other birds' parts stand still.
# Label real_tool: never skipped. Arguments: binary, source dir, scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@"
need_tool blender

frames=1,9,17,25,31
# check NAME GLB CSV FPS [FLAGS...]: Blender's pose check, its log in NAME.log.
check() {
  local name=$1 glb=$2 csv=$3 fps=$4
  shift 4
  timeout 300 blender -b --factory-startup -noaudio --python-exit-code 1 \
    -P "$src/tests/gltf/blender_pose_check.py" -- "$glb" "$csv" "$fps" "$@" \
    >"$scratch/$name.log" 2>&1
}
summary=()
for name in fig5_2_natural flock turntable_sparrow; do
  scene=$src/scenes/$name.toml
  "$bin" export "$scene" -o "$scratch/$name.glb" || fail "export of $name failed"
  "$bin" motion "$scene" --parts "$scratch/$name.csv" --frames "$frames" ||
    fail "motion --parts of $name failed"
  fps=$(sed -n 's/^fps *= *\([0-9.]*\).*/\1/p' "$scene" | head -n 1)
  check "$name" "$scratch/$name.glb" "$scratch/$name.csv" "${fps:-24}" ||
    fail "$name: Blender's check failed: $(tail -n 3 "$scratch/$name.log")"
  line=$(grep '^blender-agreement:' "$scratch/$name.log")
  [[ -n $line ]] || fail "$name: no agreement line from Blender"
  echo "$name: $line"
  summary+=("$name ${line#blender-agreement: }")
done

scene=$src/scenes/flock.toml
fps=$(sed -n 's/^fps *= *\([0-9.]*\).*/\1/p' "$scene" | head -n 1)
"$bin" export "$scene" -o "$scratch/flock_split.glb" --birds-per-animation 5 ||
  fail "export of flock with --birds-per-animation 5 failed"
check flock_split "$scratch/flock_split.glb" "$scratch/flock.csv" "${fps:-24}" every-animation ||
  fail "flock in 3 animations: Blender's check failed: $(tail -n 3 "$scratch/flock_split.log")"
line=$(grep '^blender-agreement:' "$scratch/flock_split.log")
[[ -n $line ]] || fail "flock in 3 animations: no agreement line from Blender"
echo "flock in 3 animations, every one played: $line"
summary+=("flock in 3 animations ${line#blender-agreement: }")
# Without the lines the check must fail, and by more than a centimetre.
check flock_first "$scratch/flock_split.glb" "$scratch/flock.csv" "${fps:-24}" &&
  fail "flock in 3 animations: Blender matched without playing every animation"
line=$(grep '^blender-agreement:' "$scratch/flock_first.log")
echo "flock in 3 animations, the first played: $line"
off=$(sed -n 's/.*, max \([0-9.e+-]*\) m .*/\1/p' <<<"$line")
python3 -c "import sys; sys.exit(0 if float('$off') > 0.01 else 1)" ||
  fail "flock in 3 animations, the first played: only $off m off"
finish gltf_blender "$(IFS=';'; echo "${summary[*]}")"
