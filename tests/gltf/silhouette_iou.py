# Run by Blender headless (it reads PNG and EXR alike):
#   blender -b --factory-startup -noaudio --python-exit-code 1 -P silhouette_iou.py -- \
#       A B [MIN_IOU [CUT_A CUT_B]]
# The silhouettes are the pixels whose alpha exceeds CUT (default 0.5): a
# Blender render on a transparent film, or wingbeat's ID pass copied into
# alpha (oiiotool --ch A=id: the bird's ID where a sample hit it, 0 on sky).
# A NaN anywhere fails; prints
# "silhouette-iou: I (A px, B px)" and fails below MIN_IOU.
import sys

import bpy

args = sys.argv[sys.argv.index("--") + 1:]
cuts = [float(c) for c in args[3:5]] if len(args) >= 5 else [0.5, 0.5]
masks = []
for path, cut in zip(args[:2], cuts):
    img = bpy.data.images.load(path)
    w, h = img.size
    px = list(img.pixels)
    if any(v != v for v in px):
        sys.exit(f"{path}: NaN in the pixels")
    masks.append([px[4 * i + 3] > cut for i in range(w * h)])
    sizes = (w, h)
a, b = masks
if len(a) != len(b):
    sys.exit("the two images differ in size")
inter = sum(x and y for x, y in zip(a, b))
union = sum(x or y for x, y in zip(a, b))
iou = inter / union if union else 0.0
print(f"silhouette-iou: {iou:.4f} ({sum(a)} px, {sum(b)} px)")
if len(args) > 2 and not iou >= float(args[2]):
    sys.exit(f"IoU {iou:.4f} below {args[2]}")
