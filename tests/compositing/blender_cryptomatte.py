# Blender (headless) pulls mattes by name from a wingbeat EXR with its own
# Cryptomatte node (CompositorNodeCryptomatteV2, source Image) and compares
# them with wingbeat's own masks:
#   bird:  the CryptoObject matte of the bird's name against the frame's alpha
#          (no sky, no ground: alpha is the bird's coverage), soft IoU;
#   hands: the CryptoMaterial matte of "LeftArm2, RightArm2" against the same
#          ranks decoded here from the raw channels with the manifest's IDs
#          (the spec's decoder: sum the coverage of every rank whose ID is one
#          of the names'), soft IoU.
# Prints "blender-cryptomatte: bird IoU x hands IoU y"; exits 1 below `--min`.
# Usage: blender -b --factory-startup -noaudio --python-exit-code 1 -P this.py --
#        FRAME.exr W H BIRD_NAME ALPHA.exr RANK0.exr RANK1.exr ... OUT_DIR MIN
# (RANKk.exr: CryptoMaterial's rank k as R = ID, G = coverage, B = 0).
import json
import os
import struct
import sys

import bpy
import numpy as np

args = sys.argv[sys.argv.index("--") + 1:]
frame, width, height, bird = args[0], int(args[1]), int(args[2]), args[3]
alpha_path, ranks_paths, out_dir, minimum = args[4], args[5:-2], args[-2], float(args[-1])

scene = bpy.context.scene
scene.render.engine = 'BLENDER_WORKBENCH'
scene.render.resolution_x, scene.render.resolution_y = width, height
scene.render.resolution_percentage = 100
scene.use_nodes = True
tree = scene.node_tree
image = bpy.data.images.load(frame)


def pixels(path):
    img = bpy.data.images.load(path)
    img.colorspace_settings.name = 'Non-Color'
    a = np.array(img.pixels[:], dtype=np.float64).reshape(height, width, 4)
    return a


def pull(layer, names, label):
    """The matte Blender's Cryptomatte node makes for `names`, as written."""
    for n in list(tree.nodes):
        tree.nodes.remove(n)
    c = tree.nodes.new("CompositorNodeCryptomatteV2")
    c.source = 'IMAGE'
    c.image = image
    c.layer_name = layer
    c.matte_id = names
    comp = tree.nodes.new("CompositorNodeComposite")
    comp.use_alpha = False
    tree.links.new(c.outputs["Matte"], comp.inputs["Image"])
    settings = scene.render.image_settings
    for fmt, depth, ext in (('OPEN_EXR', '32', 'exr'), ('PNG', '8', 'png')):
        settings.file_format = fmt
        settings.color_depth = depth
        settings.color_mode = 'RGB' if fmt == 'PNG' else 'RGBA'
        scene.render.filepath = os.path.join(out_dir, label + "." + ext)
        bpy.ops.render.render(write_still=True)
    return pixels(os.path.join(out_dir, label + ".exr"))[..., 0]


def soft_iou(a, b):
    return float(np.minimum(a, b).sum() / max(np.maximum(a, b).sum(), 1e-12))


# The manifest in the frame's header: Blender keeps EXR string attributes as
# the image's metadata; read the file's own header bytes instead, as a
# compositor-independent decoder would.
def manifest(type_name):
    header = open(frame, 'rb').read(1 << 20)
    keyed = {}
    pos = 0
    while True:
        pos = header.find(b"cryptomatte/", pos)
        if pos < 0:
            break
        end = header.find(b"\0", pos)
        name = header[pos:end].decode()
        type_end = header.find(b"\0", end + 1)
        size = struct.unpack("<i", header[type_end + 1:type_end + 5])[0]
        value = header[type_end + 5:type_end + 5 + size].decode()
        keyed[name] = value
        pos = type_end + 5 + size
    for name, value in keyed.items():
        if name.endswith("/name") and value == type_name:
            return json.loads(keyed[name[:-len("name")] + "manifest"])
    raise SystemExit("no cryptomatte/<key>/name = " + type_name + " in " + frame)


def decode(paths, ids):
    """The spec's decoder: each rank whose ID is wanted adds its coverage."""
    total = np.zeros((height, width))
    for p in paths:  # one rank per file: R its ID, G its coverage
        rgb = pixels(p).astype(np.float32)
        total += np.where(np.isin(rgb[..., 0], ids), rgb[..., 1], 0.0)
    return total


def id_float(hex_text):
    return struct.unpack("<f", bytes.fromhex(hex_text)[::-1])[0]


bird_matte = pull("CryptoObject", bird, "matte_bird")
alpha = pixels(alpha_path)[..., 0]
hands = ["LeftArm2", "RightArm2"]
hands_matte = pull("CryptoMaterial", ", ".join(hands), "matte_hands")
parts = manifest("CryptoMaterial")
own = decode(ranks_paths, np.array([id_float(parts[h]) for h in hands], dtype=np.float32))
bird_iou, hands_iou = soft_iou(bird_matte, alpha), soft_iou(hands_matte, own)
print("blender-cryptomatte: bird IoU %.4f (%.0f px) hands IoU %.4f (%.0f px)"
      % (bird_iou, alpha.sum(), hands_iou, own.sum()))
if min(bird_iou, hands_iou) < minimum or alpha.sum() < 100 or own.sum() < 20:
    sys.exit(1)
