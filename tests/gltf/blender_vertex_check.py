# Run by Blender headless (tests/cli/gltf_fan_tail.sh, gltf_blender_skinned.sh):
#   blender -b --factory-startup -noaudio --python-exit-code 1 -P blender_vertex_check.py -- \
#       FILE.glb VERTICES.csv FPS OBJECT BIRD PART MAX_M [FIRST]
# Imports wingbeat's glTF export with Blender's own glTF add-on and compares
# the vertices of Blender's evaluated mesh of OBJECT (its shape keys and its
# armature applied, in the world) with the rows of VERTICES.csv (written by
# `wingbeat export --vertices`: what wingbeat's renderer draws) for BIRD's
# PART, vertex by vertex (the importer keeps a primitive's vertex order and
# puts the primitives one after another: PART's vertex i is Blender's
# FIRST + i, FIRST 0 unless given), at every time the CSV has. Prints one line
#   blender-vertices: <n> vertices at <k> times, max <m> m (vertex <i> at <t> s)
# and fails (exit 1) past MAX_M metres.
import csv
import math
import sys

import numpy

# Blender 3.4's glTF importer still uses numpy.bool, which numpy 1.24 removed.
if not hasattr(numpy, "bool") or numpy.bool is not bool:
    numpy.bool = bool

import bpy  # noqa: E402
from mathutils import Matrix, Vector  # noqa: E402

args = sys.argv[sys.argv.index("--") + 1:]
glb, vertices_csv, fps, object_name, bird, part, max_m = args[:7]
fps = float(fps)
max_m = float(max_m)
first = int(args[7]) if len(args) > 7 else 0

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
# The importer puts a key at time t on frame t·fps of the scene's rate.
scene.render.fps = round(fps)
scene.render.fps_base = round(fps) / fps
bpy.ops.import_scene.gltf(filepath=glb)

# glTF is +Y up, Blender +Z up: the importer maps (x, y, z) to (x, -z, y).
C_inv = Matrix(((1, 0, 0), (0, 0, 1), (0, -1, 0)))

obj = bpy.data.objects.get(object_name)
if obj is None or obj.type != "MESH":
    sys.exit("Blender has no mesh object named %s (objects: %s)" %
             (object_name, ", ".join(sorted(o.name for o in bpy.data.objects))[:400]))

want = {}
for r in csv.DictReader(open(vertices_csv)):
    if r["bird"] == bird and r["part"] == part:
        want.setdefault(float(r["time_s"]), {})[int(r["vertex"])] = Vector(
            (float(r["x"]), float(r["y"]), float(r["z"])))
if not want:
    sys.exit("no rows for %s %s in %s" % (bird, part, vertices_csv))



def worst_error():
    """The largest distance between Blender's and wingbeat's vertices, and where."""
    worst = (0.0, -1, 0.0)
    count = 0
    for t, rows in sorted(want.items()):
        f = t * scene.render.fps / scene.render.fps_base
        whole = math.floor(f + 1e-9)
        scene.frame_set(whole, subframe=max(0.0, f - whole))
        evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
        mesh = evaluated.to_mesh()
        n = len(mesh.vertices)
        if n != len(rows) and (first == 0 or n < first + len(rows)):
            sys.exit("%s has %d vertices in Blender, %d in wingbeat's %s" %
                     (object_name, n, len(rows), part))
        mw = evaluated.matrix_world
        for i, p in rows.items():
            d = (C_inv @ (mw @ mesh.vertices[first + i].co) - p).length
            count += 1
            if d > worst[0]:
                worst = (d, i, t)
        evaluated.to_mesh_clear()
    return worst, count


worst, count = worst_error()
print("blender-vertices: %d vertices at %d times, max %.3g m (vertex %d at %.4f s)" %
      (count, len(want), worst[0], worst[1], worst[2]))
# What the check would see without the shape keys (the tail's fans): the
# closed tail where wingbeat draws a fanned one.
keys = obj.data.shape_keys.key_blocks[1:] if obj.data.shape_keys else []
if keys:
    for k in keys:
        k.mute = True
    print("without its %d shape keys: max %.3g m" % (len(keys), worst_error()[0][0]))
if worst[0] > max_m:
    sys.exit("Blender's %s differs from wingbeat's past %g m" % (object_name, max_m))
