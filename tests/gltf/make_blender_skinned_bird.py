# Run by Blender headless (tests/cli/gltf_blender_skinned.sh):
#   blender -b --factory-startup -noaudio --python-exit-code 1 -P make_blender_skinned_bird.py -- OUT.glb
# Models a bird the way a rigger would for wingbeat's skinned form
# (docs/gltf.md): one mesh (body, head, tail and both wings as one continuous
# loft each) deformed by an armature whose bones are named by the rig with a
# prefix (hawk_Body, hawk_LeftArm1, ...), bone heads at the pivots, in the
# zero pose (wings spread along ±X, the bird facing Blender's −Y). Weights
# are smooth: across each shoulder the wing blends from Body to Arm1, across
# each wrist from Arm1 to Arm2, linearly over a few centimetres, so the wing
# bends rather than breaks. Exports binary glTF with +Y up and the skin.
import sys

import numpy

if not hasattr(numpy, "bool") or numpy.bool is not bool:
    numpy.bool = bool

import bmesh  # noqa: E402
import bpy  # noqa: E402
from mathutils import Matrix, Vector  # noqa: E402

out = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
PREFIX = "hawk_"
SHOULDER_X, WRIST_X, TIP_X, WING_Z = 0.06, 0.32, 0.62, 0.03
# The blend zones (|x| in metres): Body → Arm1 over [0.04, 0.12], Arm1 →
# Arm2 over [0.26, 0.38], each centred near its joint.
SHOULDER_ZONE, WRIST_ZONE = (0.04, 0.12), (0.26, 0.38)

# --- the armature -------------------------------------------------------------
arm_data = bpy.data.armatures.new("hawk")
arm = bpy.data.objects.new("hawk", arm_data)
bpy.context.scene.collection.objects.link(arm)
bpy.context.view_layer.objects.active = arm
bpy.ops.object.mode_set(mode="EDIT")


def bone(name, head, tail, parent=None):
    b = arm_data.edit_bones.new(PREFIX + name)
    b.head, b.tail = Vector(head), Vector(tail)
    if parent:
        b.parent = arm_data.edit_bones[PREFIX + parent]
        b.use_connect = False


bone("Body", (0, 0, 0), (0, -0.12, 0))
bone("Head", (0, -0.2, 0.03), (0, -0.29, 0.03), "Body")
bone("Tail", (0, 0.19, 0), (0, 0.33, 0), "Body")
for side, sx in (("Left", 1), ("Right", -1)):
    bone(side + "Arm1", (sx * SHOULDER_X, -0.03, WING_Z), (sx * WRIST_X, -0.03, WING_Z), "Body")
    bone(side + "Arm2", (sx * WRIST_X, -0.03, WING_Z), (sx * TIP_X, -0.03, WING_Z), side + "Arm1")
bpy.ops.object.mode_set(mode="OBJECT")

# --- the mesh -----------------------------------------------------------------
bm = bmesh.new()
groups = []  # per vertex: {bone: weight}
materials = {"plumage": (0.5, 0.32, 0.16), "face": (0.9, 0.88, 0.8), "hand": (0.12, 0.1, 0.09)}
face_material = []


def add_sphere(centre, radii, weights, mat):
    made = bmesh.ops.create_uvsphere(bm, u_segments=24, v_segments=12, radius=1.0,
                                     matrix=Matrix.Translation(Vector(centre)) @
                                     Matrix.Diagonal((*radii, 1.0)))
    for v in made["verts"]:
        groups.append(dict(weights))
    faces = {f for v in made["verts"] for f in v.link_faces}
    return faces, mat


def wing_weights(ax):
    """Smooth weights along the wing at |x| = ax."""
    lo, hi = SHOULDER_ZONE
    body = min(1.0, max(0.0, (hi - ax) / (hi - lo)))
    lo, hi = WRIST_ZONE
    hand = min(1.0, max(0.0, (ax - lo) / (hi - lo)))
    return body, 1.0 - body - hand, hand


def add_wing(sx, side):
    sections, n = [], 40
    for i in range(n):
        ax = 0.05 + (TIP_X - 0.05) * i / (n - 1)
        t = (ax - 0.05) / (TIP_X - 0.05)
        lead, trail = -0.1 + 0.05 * t, 0.1 - 0.07 * t * t
        h = 0.012 * (1 - 0.7 * t)
        ring = [bm.verts.new((sx * ax, y, WING_Z + dz)) for y, dz in
                ((lead, h), (trail, h), (trail, -h), (lead, -h))]
        body, arm1, hand = wing_weights(ax)
        w = {"Body": body, side + "Arm1": arm1, side + "Arm2": hand}
        for _ in ring:
            groups.append({k: v for k, v in w.items() if v > 0})
        sections.append((ring, ax))
    for (a, ax), (b, _) in zip(sections, sections[1:]):
        for k in range(4):
            quad = (a[k], a[(k + 1) % 4], b[(k + 1) % 4], b[k])
            f = bm.faces.new(quad)
            face_material.append((f, "hand" if ax > WRIST_ZONE[1] else "plumage"))
    for ring, _ in (sections[0], sections[-1]):
        face_material.append((bm.faces.new(ring), "plumage"))


for faces, mat in (add_sphere((0, 0, 0), (0.08, 0.21, 0.07), {"Body": 1.0}, "plumage"),
                   add_sphere((0, -0.25, 0.04), (0.045, 0.055, 0.045), {"Head": 1.0}, "face")):
    face_material.extend((f, mat) for f in faces)
tail = bmesh.ops.create_cube(bm, size=1.0, matrix=Matrix.Translation((0, 0.28, 0)) @
                             Matrix.Diagonal((0.16, 0.18, 0.015, 1.0)))
groups.extend({"Tail": 1.0} for _ in tail["verts"])
face_material.extend((f, "plumage") for f in {f for v in tail["verts"] for f in v.link_faces})
add_wing(1, "Left")
add_wing(-1, "Right")

# Every piece is closed: face its polygons outwards (wingbeat shades two
# sides but lights by the file's normals, as glTF means them).
bmesh.ops.recalc_face_normals(bm, faces=bm.faces[:])
mesh = bpy.data.meshes.new(PREFIX + "mesh")
names = list(materials)
for name, rgb in materials.items():
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    bsdf = m.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*rgb, 1.0)
    bsdf.inputs["Roughness"].default_value = 0.6
    mesh.materials.append(m)
for f, mat in face_material:
    f.material_index = names.index(mat)
bm.verts.index_update()
bm.to_mesh(mesh)
bm.free()
for p in mesh.polygons:
    p.use_smooth = True
obj = bpy.data.objects.new(PREFIX + "mesh", mesh)
bpy.context.scene.collection.objects.link(obj)
for v, w in zip(mesh.vertices, groups):
    for name, weight in w.items():
        g = obj.vertex_groups.get(PREFIX + name) or obj.vertex_groups.new(name=PREFIX + name)
        g.add([v.index], weight, "REPLACE")
obj.parent = arm
mod = obj.modifiers.new("armature", "ARMATURE")
mod.object = arm

bpy.ops.export_scene.gltf(filepath=out, export_format="GLB", export_yup=True, export_apply=False,
                          export_animations=False, export_skins=True)
print("made", out, len(mesh.vertices), "vertices")
