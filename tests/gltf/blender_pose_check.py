# Run by Blender headless (tests/cli/gltf_blender.sh, gltf_skinned.sh):
#   blender -b --factory-startup -noaudio --python-exit-code 1 -P blender_pose_check.py -- \
#       FILE.glb PARTS.csv FPS [skinned] [every-animation]
# Imports wingbeat's glTF export with Blender's own glTF add-on and compares
# every bird part's world transform at each frame of PARTS.csv (written by
# `wingbeat motion SCENE --parts`) with Blender's: the part's object, or with
# `skinned` (`wingbeat export --skinned`) the part's joint. Blender turns
# joints into bones of an armature and may turn each bone to point at its
# child; the export's rest pose has every joint unrotated, so a bone's own
# rest rotation is that turn, and pose · rest⁻¹ is the joint's rotation.
# With `every-animation` (an export of more birds than --birds-per-animation)
# it first runs docs/gltf.md's lines that play every animation, not only the
# first that Blender's importer makes active.
# Prints one line
#   blender-agreement: <n> transforms, max <m> m, max <deg> deg
# and fails (exit 1) past 1e-4 m or 0.05°.
import csv
import math
import sys

import numpy

# Blender 3.4's glTF importer still uses numpy.bool, which numpy 1.24 removed.
if not hasattr(numpy, "bool") or numpy.bool is not bool:
    numpy.bool = bool

import bpy  # noqa: E402
from mathutils import Matrix, Quaternion, Vector  # noqa: E402

MAX_M = 1e-4
MAX_DEG = 0.05

args = sys.argv[sys.argv.index("--") + 1:]
glb, parts_csv, fps = args[:3]
fps = float(fps)
skinned = "skinned" in args[3:]
every_animation = "every-animation" in args[3:]

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
# The importer puts a key at time t on frame t·fps of the scene's rate.
scene.render.fps = round(fps)
scene.render.fps_base = round(fps) / fps
bpy.ops.import_scene.gltf(filepath=glb)

if every_animation:
    # docs/gltf.md, "Large flocks: an animation per 1000 birds", as a user runs it.
    # Blender 3.4 makes the file's first animation active and stashes the
    # others as muted NLA tracks: give every object (and shape-key set)
    # that has no active action the one its track holds.
    for owner in list(bpy.data.objects) + list(bpy.data.shape_keys):
        ad = owner.animation_data
        if ad and ad.action is None and ad.nla_tracks:
            ad.action = ad.nla_tracks[0].strips[0].action

# glTF is +Y up, Blender +Z up: the importer maps (x, y, z) to (x, -z, y),
# vertices and transforms alike, so a world matrix M in Blender is C·M_gltf·C⁻¹.
C = Matrix(((1, 0, 0), (0, 0, -1), (0, 1, 0)))
C_inv = C.transposed()



def world_transform(name):
    """Part `name`'s world position and rotation in glTF axes, as Blender has it."""
    if skinned:
        arm = next((o for o in scene.objects if o.type == "ARMATURE" and name in o.pose.bones),
                   None)
        if arm is None:
            sys.exit("Blender has no bone named " + name)
        pose = arm.matrix_world @ arm.pose.bones[name].matrix
        rest = arm.matrix_world @ arm.data.bones[name].matrix_local
        turn = pose.to_3x3().normalized() @ rest.to_3x3().normalized().inverted()
        return C_inv @ pose.to_translation(), (C_inv @ turn @ C).to_quaternion()
    obj = bpy.data.objects.get(name)
    if obj is None:
        sys.exit("Blender has no object named " + name)
    mw = obj.matrix_world
    return C_inv @ mw.to_translation(), (C_inv @ mw.to_3x3().normalized() @ C).to_quaternion()


rows = list(csv.DictReader(open(parts_csv)))
if not rows:
    sys.exit("no rows in " + parts_csv)
by_frame = {}
for r in rows:
    by_frame.setdefault(int(r["frame"]), []).append(r)

max_m = 0.0
max_deg = 0.0
count = 0
worst_m = worst_deg = "-"
for frame, frame_rows in sorted(by_frame.items()):
    t = float(frame_rows[0]["time_s"])
    f = t * scene.render.fps / scene.render.fps_base
    whole = math.floor(f + 1e-9)
    scene.frame_set(whole, subframe=max(0.0, f - whole))
    for r in frame_rows:
        name = r["bird"] + "." + r["part"]
        pos, rot = world_transform(name)
        want_p = Vector((float(r["x"]), float(r["y"]), float(r["z"])))
        want_q = Quaternion((float(r["qw"]), float(r["qx"]), float(r["qy"]), float(r["qz"])))
        dm = (pos - want_p).length
        # The angle of the rotation between the two, from atan2 rather than
        # acos(dot): acos is blind below ~0.05° in float data, the very limit.
        d = want_q.normalized().conjugated() @ rot.normalized()
        deg = math.degrees(2 * math.atan2(math.sqrt(d.x * d.x + d.y * d.y + d.z * d.z), abs(d.w)))
        count += 1
        if dm > max_m:
            worst_m = "%s at frame %d" % (name, frame)
        if deg > max_deg:
            worst_deg = "%s at frame %d" % (name, frame)
        max_m = max(max_m, dm)
        max_deg = max(max_deg, deg)

print("blender-agreement: %d transforms, max %.3g m (%s), max %.3g deg (%s)" %
      (count, max_m, worst_m, max_deg, worst_deg))
if max_m > MAX_M or max_deg > MAX_DEG:
    sys.exit("Blender's pose differs from wingbeat's past %g m / %g deg" % (MAX_M, MAX_DEG))
