#!/usr/bin/env bash
# `wingbeat export --skinned`: one skinned mesh per bird, the rig's part nodes
# its joints, the wings weighted smoothly across shoulder and wrist (the
# rest 1.0 to its part; docs/gltf.md). The Khronos validator
# reports 0 errors and 0 warnings; Blender imports it headless as armatures
# and, at 5 frames of two scenes, every joint's world position and rotation
# match `wingbeat motion --parts` within 1e-4 m and 0.05°
# (tests/gltf/blender_pose_check.py … skinned). Label real_tool: never skipped.
# Arguments: binary, source dir, scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@"
cd "$scratch" || exit 1
need_tool blender node
report=""
for scene in fig5_2_natural flock; do
  frames=$([[ $scene == flock ]] && echo 1,17,33,49,72 || echo 1,20,33,50,66)
  "$bin" export "$src/scenes/$scene.toml" --skinned -o "$scene.glb" 2>/dev/null ||
    fail "$scene: export --skinned failed"
  node "$src/tools/node/validate-gltf.mjs" "$scene.glb" >"$scene.validate" 2>&1 ||
    fail "$scene: validator: $(cat "$scene.validate")"
  grep -q ': 0 errors, 0 warnings' "$scene.validate" || fail "$scene: $(cat "$scene.validate")"
  python3 - "$scene.glb" <<'PY' || fail "$scene: the skinned form is not one skinned mesh per bird"
import json, struct, sys
b = open(sys.argv[1], "rb").read()
d = json.loads(b[20:20 + struct.unpack_from("<I", b, 12)[0]])
skinned = [n for n in d["nodes"] if "skin" in n]
birds = [n for n in d["nodes"] if n.get("name", "").endswith(".Body")]
assert len(skinned) == len(birds) == len(d["skins"]), (len(skinned), len(birds))
assert not any("mesh" in n for n in d["nodes"] if "." in n.get("name", "") and
               n["name"].rsplit(".", 1)[1] in ("Body", "Head", "Tail", "LeftArm1")), "parts still hold meshes"
for s in d["skins"]:
    assert len(s["joints"]) == 7, s
for p in d["meshes"][skinned[0]["mesh"]]["primitives"]:
    assert "JOINTS_0" in p["attributes"] and "WEIGHTS_0" in p["attributes"], p
PY
  "$bin" motion "$src/scenes/$scene.toml" --parts "$scene.csv" --frames "$frames" 2>/dev/null ||
    fail "$scene: motion --parts failed"
  timeout 600 blender -b --factory-startup -noaudio --python-exit-code 1 \
    -P "$src/tests/gltf/blender_pose_check.py" -- "$scene.glb" "$scene.csv" 24 skinned >"$scene.log" 2>&1 ||
    fail "$scene: Blender's joint check failed: $(grep -E 'agreement|differs|Error' "$scene.log" | head -n 3)"
  line=$(grep '^blender-agreement:' "$scene.log")
  report+="$scene: ${line#blender-agreement: }; "
done
# Where the vertices go (the inverse bind matrices): Blender's Cycles renders
# the skinned and the rigid export of frame 50 alike (tools/gallery/blender_render.py).
"$bin" export "$src/scenes/fig5_2_natural.toml" -o rigid.glb 2>/dev/null || fail "rigid export failed"
for form in rigid fig5_2_natural; do
  timeout 600 blender -b --factory-startup -noaudio --python-exit-code 1 \
    -P "$src/tools/gallery/blender_render.py" -- "$form.glb" 2.0416667 24 320 180 8 "$scratch/$form.png" \
    >"$form.render.log" 2>&1 || fail "Blender could not render $form.glb: $(tail -n 3 "$form.render.log")"
done
"$bin" compare rigid.png fig5_2_natural.png --fail 0.2 --failpercent 0.2 >render.txt
(($? <= 1)) || fail "Blender renders the skinned gull elsewhere than the rigid one: $(cat render.txt)"
report+="Cycles, skinned against rigid: $(grep -E 'over 0.2 \(--fail\)' render.txt | sed 's/^ *//')"
finish gltf_skinned "$report"
