#!/usr/bin/env bash
# A skinned bird made in Blender (tests/gltf/make_blender_skinned_bird.py,
# headless: one mesh, an armature with bones named by the rig, smooth weights
# across shoulders and wrists) flies in a scene as `mesh = "hawk.glb"`:
# - the render shows it flapping: the bird's silhouette (the EXR's ID pass)
#   at frames half a beat apart overlaps by IoU < 0.85, frozen at one phase
#   by > 0.93 (the edge pixels' sampling noise: 0.96); motion-blurred (3 shutter steps on Embree's multi-time-step
#   triangles) the same bytes with 1 and 2 threads and no NaN;
# - the export of that scene writes the bird as a skin with the file's own
#   weights (vertices bound to two joints), validated with 0 errors and 0
#   warnings, and Blender, importing that export and deforming the mesh
#   with its own armature, renders the bird where wingbeat does: silhouette
#   IoU >= 0.9 at an upstroke and a downstroke frame; at frames where the
#   wrist bends by 52°, every vertex of Blender's deformed mesh is where
#   wingbeat's linear blend skinning puts it, within 1e-5 m.
# Label real_tool: never skipped. Arguments: binary, source dir, scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@" out
cd "$scratch" || exit 1
need_tool blender node oiiotool
blend() { timeout 600 blender -b --factory-startup -noaudio --python-exit-code 1 "$@"; }
blend -P "$src/tests/gltf/make_blender_skinned_bird.py" -- "$scratch/hawk.glb" >make.log 2>&1 ||
  fail "Blender could not make the skinned bird: $(tail -n 3 make.log)"

# Flapping in place, seen from above and ahead (the wings' planform,
# foreshortened as they beat): frames 1 and 4 are half a beat apart.
write_flapping_scene hawk.toml hawk "0, 5, 1.6" 8
sed 's/^mode = "level"/mode = "level"\nfreeze_phase = 30/' hawk.toml >frozen.toml
sed 's/^shutter = 0/shutter = 0.5\ntime_steps = 3/' hawk.toml >blurred.toml
"$bin" render hawk.toml --frames 1,4 --out "$scratch/out/hawk.####.exr" --quiet 2>render.err ||
  fail "render of the skinned bird failed: $(cat render.err)"
[[ -s render.err ]] && fail "warnings for a clean Blender bird: $(cat render.err)"
"$bin" render frozen.toml --frames 1,4 --out "$scratch/out/frozen.####.exr" --quiet ||
  fail "render of the frozen bird failed"
# A wingbeat silhouette: the ID pass as alpha (the bird's ID where a sample hit it).
mask() { oiiotool "$1" --ch R=id,G=id,B=id,A=id -o "$2" || fail "oiiotool could not read $1"; }
iou() { blend -P "$src/tests/gltf/silhouette_iou.py" -- "$@" 2>&1 | grep -E '^silhouette-iou|IoU|NaN|Error'; }
for f in hawk.0001 hawk.0004 frozen.0001 frozen.0004; do mask out/$f.exr out/$f.mask.exr; done
flap=$(iou out/hawk.0001.mask.exr out/hawk.0004.mask.exr) || fail "silhouette check failed: $flap"
awk '{exit !($2 < 0.85)}' <<<"${flap#silhouette-iou: }" ||
  fail "half a beat apart the silhouettes agree ($flap): the wings do not beat?"
frozen=$(iou out/frozen.0001.mask.exr out/frozen.0004.mask.exr 0.93) || fail "frozen, the bird moves: $frozen"
# (PNGs: an EXR's header carries the time it was written.)
for t in 1 2; do
  "$bin" render blurred.toml --frames 4 --threads $t --out "$scratch/out/blur$t.####.png" --quiet ||
    fail "motion-blurred render with $t threads failed"
done
cmp -s out/blur1.0004.png out/blur2.0004.png || fail "1 and 2 threads give different bytes"
"$bin" render blurred.toml --frames 4 --out "$scratch/out/blur1.####.exr" --quiet ||
  fail "motion-blurred EXR render failed"
oiiotool --stats out/blur1.0004.exr | grep NanCount | grep -qvE 'NanCount:( 0)+ *$' &&
  fail "NaN in the blurred frame: $(oiiotool --stats out/blur1.0004.exr | grep NanCount)"
mask out/blur1.0004.exr out/blur.mask.exr
blur=$(iou out/hawk.0004.mask.exr out/blur.mask.exr 0.8) || fail "the blurred bird is elsewhere: $blur"

"$bin" export hawk.toml -o flight.glb || fail "export of the skinned bird's flight failed"
node "$src/tools/node/validate-gltf.mjs" flight.glb >validate.txt 2>&1 || fail "validator: $(cat validate.txt)"
grep -q ': 0 errors, 0 warnings' validate.txt || fail "validator: $(cat validate.txt)"
blended=$(python3 - flight.glb <<'PY'
import json, struct, sys
b = open(sys.argv[1], "rb").read()
n = struct.unpack_from("<I", b, 12)[0]
d = json.loads(b[20:20 + n])
binary = b[20 + n + 8:]
assert len(d["skins"]) == 1 and len(d["skins"][0]["joints"]) == 7, d["skins"]
prim = d["meshes"][[x for x in d["nodes"] if "skin" in x][0]["mesh"]]["primitives"][0]
acc = d["accessors"][prim["attributes"]["WEIGHTS_0"]]
view = d["bufferViews"][acc["bufferView"]]
w = struct.unpack_from("<%df" % (4 * acc["count"]), binary, view.get("byteOffset", 0) + acc.get("byteOffset", 0))
two = sum(1 for i in range(acc["count"]) if w[4 * i + 1] > 0.01)
assert two > 0, "no vertex is bound to two joints"
print(two, "of", acc["count"])
PY
) || fail "the export does not carry the file's smooth weights: $blended"
report="flapping: $flap; frozen: $frozen; blurred vs sharp: $blur; export: $blended vertices on two joints"

# The smooth blend itself, which the silhouettes cannot see: at frames 2-5
# the wrist bends by up to 52° and the shoulder by up to 42.5°
# (`motion --parts`), and every vertex of Blender's evaluated mesh (its
# armature deforming the exported skin) is where wingbeat's own linear
# blend skinning puts it (`export --vertices`) within 1e-5 m. Skinning
# broken to rigid parts (each vertex on its heaviest joint) is 3 cm off.
"$bin" motion hawk.toml --parts parts.csv --frames 2-5 || fail "motion --parts failed"
wrist=$(python3 - parts.csv <<'PY'
import csv, math, sys
q = {}
for r in csv.DictReader(open(sys.argv[1])):
    q[(r["frame"], r["part"])] = [float(r[k]) for k in ("qw", "qx", "qy", "qz")]
print("%.1f" % max(math.degrees(2 * math.acos(min(1, abs(sum(
    a * b for a, b in zip(q[(f, "LeftArm1")], q[(f, "LeftArm2")])))))) for f, _ in q))
PY
)
awk -v w="$wrist" 'BEGIN { exit !(w >= 40) }' || fail "the wrist bends only ${wrist}° at frames 2-5"
"$bin" export hawk.toml --frames 2-5 --vertices drawn.csv || fail "export --vertices failed"
blend -P "$src/tests/gltf/blender_vertex_check.py" -- flight.glb drawn.csv 24 hawk.skinned hawk skin \
  1e-5 >vertices.log 2>&1 ||
  fail "Blender's skinning differs from wingbeat's: $(grep -E 'blender-|differs|Error' vertices.log)"
report+="; wrist bent ${wrist}°, Blender's skin vs wingbeat's: $(grep '^blender-vertices:' vertices.log)"
# Blender's silhouette is its film's alpha above 0.01, as wingbeat's is any
# sample's hit: both count a pixel the wing crosses at all.
for frame in 1 4; do
  time=$(awk -v f=$frame 'BEGIN { printf "%.7f", (f - 1) / 24 }')
  blend -P "$src/tools/gallery/blender_render.py" -- flight.glb "$time" 24 320 180 16 \
    "$scratch/out/blender.$frame.png" alpha >blender.$frame.log 2>&1 ||
    fail "Blender could not render the export: $(tail -n 3 blender.$frame.log)"
  agree=$(iou "out/hawk.000$frame.mask.exr" "out/blender.$frame.png" 0.9 0.5 0.01) ||
    fail "frame $frame: Blender deforms the bird elsewhere than wingbeat: $agree"
  report+="; frame $frame wingbeat vs Blender's armature: $agree"
done
finish gltf_blender_skinned "$report"
