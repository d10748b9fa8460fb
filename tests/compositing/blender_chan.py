# Blender's own Nuke .chan importer (io_anim_nuke_chan, rotation order ZXY,
# Y up kept) reads wingbeat's --camera-track onto a camera; at each frame the
# camera's position, view direction (−Z) and up (+Y) must be the camera the
# frame's EXR header names (worldToCamera), and its vertical field of view
# the one in the file. Prints "blender-chan: ..."; exits 1 past the tolerance.
# Usage: blender ... -P this.py -- TRACK.chan EXPECTED.txt
#   EXPECTED.txt: one line per frame: frame px py pz fx fy fz ux uy uz vfov_deg
import math
import sys

import addon_utils
import bpy
from mathutils import Vector

track, expected = sys.argv[sys.argv.index("--") + 1:]
addon_utils.enable("io_anim_nuke_chan", default_set=True)
bpy.ops.object.camera_add()
cam = bpy.context.active_object
bpy.ops.import_scene.import_chan(filepath=track, z_up=False, rotation_order='ZXY')
worst_pos = worst_deg = worst_fov = 0.0
frames = 0
for line in open(expected):
    f, *v = line.split()
    v = [float(x) for x in v]
    bpy.context.scene.frame_set(int(f))
    m = cam.matrix_world
    pos = m.to_translation()
    forward = -(m.to_3x3() @ Vector((0, 0, 1)))
    up = m.to_3x3() @ Vector((0, 1, 0))
    want_p, want_f, want_u = Vector(v[0:3]), Vector(v[3:6]), Vector(v[6:9])
    worst_pos = max(worst_pos, (pos - want_p).length)
    worst_deg = max(worst_deg, math.degrees(forward.angle(want_f)), math.degrees(up.angle(want_u)))
    worst_fov = max(worst_fov, abs(math.degrees(cam.data.angle_y) - float(v[9])))
    frames += 1
print("blender-chan: %d frames, position within %.2g m, axes within %.3g deg, vfov within %.3g deg"
      % (frames, worst_pos, worst_deg, worst_fov))
if frames < 2 or worst_pos > 1e-3 or worst_deg > 0.01 or worst_fov > 0.01:
    sys.exit(1)
