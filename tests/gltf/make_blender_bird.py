# Run by Blender headless (tests/cli/gltf_blender_bird.sh):
#   blender -b --factory-startup -noaudio --python-exit-code 1 -P make_blender_bird.py -- OUT.glb
# Models a simple bird the way a rigger would for wingbeat's rigid-parts form
# (docs/gltf.md): seven objects named <prefix><Part>, parented as the rig,
# each object's origin at its pivot, in the zero pose (wings spread along ±X,
# the bird facing Blender's −Y, which the glTF exporter turns into +Z), one
# material colour per part. Exports binary glTF with +Y up.
import sys

import numpy

if not hasattr(numpy, "bool") or numpy.bool is not bool:
    numpy.bool = bool

import bpy  # noqa: E402
from mathutils import Matrix, Vector  # noqa: E402

out = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
PREFIX = "kite:"  # any prefix ending in '.', ':' or '_' is allowed


def material(name, rgb):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    bsdf = m.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*rgb, 1.0)
    bsdf.inputs["Roughness"].default_value = 0.6
    return m


def part(name, pivot, size, offset, rgb, parent=None, sphere=False):
    """A box (or sphere) of `size` whose centre sits `offset` from the object's origin at `pivot`
    (world, Blender axes)."""
    if sphere:
        bpy.ops.mesh.primitive_uv_sphere_add(segments=24, ring_count=12, radius=1.0)
    else:
        bpy.ops.mesh.primitive_cube_add(size=2.0)
    obj = bpy.context.active_object
    obj.name = PREFIX + name
    obj.data.name = PREFIX + name
    obj.data.transform(Matrix.Diagonal((*[s / 2 for s in size], 1.0)))
    obj.data.transform(Matrix.Translation(Vector(offset)))
    obj.location = Vector(pivot)
    obj.data.materials.append(material(name, rgb))
    bpy.context.view_layer.update()
    if parent is not None:
        world = obj.matrix_world.copy()
        obj.parent = parent
        obj.matrix_world = world
    return obj


# Blender axes: X the bird's left, -Y forward, Z up. Metres; a 1.2 m span.
body = part("Body", (0, 0, 0), (0.16, 0.42, 0.14), (0, 0, 0), (0.55, 0.35, 0.2), sphere=True)
part("Head", (0, -0.2, 0.03), (0.09, 0.1, 0.09), (0, -0.04, 0.01), (0.9, 0.9, 0.85), body, sphere=True)
part("Tail", (0, 0.19, 0.0), (0.16, 0.16, 0.015), (0, 0.08, 0), (0.3, 0.2, 0.1), body)
la1 = part("LeftArm1", (0.06, -0.03, 0.03), (0.26, 0.16, 0.02), (0.13, 0.02, 0), (0.5, 0.3, 0.15), body)
part("LeftArm2", (0.32, -0.03, 0.03), (0.28, 0.13, 0.015), (0.14, 0.03, 0), (0.1, 0.1, 0.1), la1)
ra1 = part("RightArm1", (-0.06, -0.03, 0.03), (0.26, 0.16, 0.02), (-0.13, 0.02, 0), (0.5, 0.3, 0.15), body)
part("RightArm2", (-0.32, -0.03, 0.03), (0.28, 0.13, 0.015), (-0.14, 0.03, 0), (0.1, 0.1, 0.1), ra1)

bpy.ops.export_scene.gltf(filepath=out, export_format="GLB", export_yup=True, export_apply=False,
                          export_animations=False)
print("made", out)
