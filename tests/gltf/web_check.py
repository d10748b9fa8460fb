#!/usr/bin/env python3
# Checks a screenshot of the `--html` page against the glTF the page plays:
#   web_check.py EXPORT.gltf SCREENSHOT.png TIME BIRD OTHER_TIME
# Projects the bird's Body at TIME through the exported camera (glTF §3.10:
# the camera looks down its local −Z, yfov vertical) and requires bird-coloured
# pixels there, the page's plain background where the bird is at OTHER_TIME
# (it has flown on), and mostly background elsewhere. Prints one line and
# exits 1 on failure.
import base64
import json
import math
import struct
import sys
import zlib


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(path + ": not a PNG")
    pos, idat, width, height, ctype = 8, b"", 0, 0, 0
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or interlace != 0 or ctype not in (2, 6):
                sys.exit(path + ": only 8-bit RGB(A), non-interlaced PNGs are read here")
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    bpp = 4 if ctype == 6 else 3
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return width, height, lambda x, y: tuple(rows[y][x * bpp:x * bpp + 3])


def qmul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def qrot(q, v):
    x, y, z, _ = qmul(qmul(q, (v[0], v[1], v[2], 0)), (-q[0], -q[1], -q[2], q[3]))
    return (x, y, z)


gltf_path, png_path, t, bird, t_other = sys.argv[1:6]
t, t_other = float(t), float(t_other)
g = json.load(open(gltf_path))
buf = base64.b64decode(g["buffers"][0]["uri"].split(",", 1)[1])


def floats(acc):
    a = g["accessors"][acc]
    v = g["bufferViews"][a["bufferView"]]
    n = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[a["type"]]
    off = v.get("byteOffset", 0) + a.get("byteOffset", 0)
    flat = struct.unpack_from("<%df" % (a["count"] * n), buf, off)
    return [flat[i * n:(i + 1) * n] for i in range(a["count"])]


def local_at(node, time):
    n = g["nodes"][node]
    tr, rot = tuple(n.get("translation", (0, 0, 0))), tuple(n.get("rotation", (0, 0, 0, 1)))
    for anim in g.get("animations", []):
        for ch in anim["channels"]:
            if ch["target"]["node"] != node:
                continue
            s = anim["samplers"][ch["sampler"]]
            keys = [k[0] for k in floats(s["input"])]
            k = min(range(len(keys)), key=lambda i: abs(keys[i] - time))
            value = floats(s["output"])[k]
            if ch["target"]["path"] == "translation":
                tr = value
            else:
                rot = value
    return tr, rot


parent = {c: i for i, n in enumerate(g["nodes"]) for c in n.get("children", [])}


def world_at(node, time):
    tr, rot = local_at(node, time)
    while node in parent:
        node = parent[node]
        ptr, prot = local_at(node, time)
        r = qrot(prot, tr)
        tr, rot = (r[0] + ptr[0], r[1] + ptr[1], r[2] + ptr[2]), qmul(prot, rot)
    return tr, rot


names = {n.get("name"): i for i, n in enumerate(g["nodes"])}
cam_node = names["camera"]
cam = g["cameras"][g["nodes"][cam_node]["camera"]]["perspective"]
width, height, pixel = read_png(png_path)


def project(p, time):
    c, q = world_at(cam_node, time)
    d = qrot((-q[0], -q[1], -q[2], q[3]), (p[0] - c[0], p[1] - c[1], p[2] - c[2]))
    th = math.tan(cam["yfov"] / 2)
    aspect = width / height
    sx, sy = d[0] / -d[2] / (th * aspect), d[1] / -d[2] / th
    return (sx + 1) / 2 * width, (1 - sy) / 2 * height


background = pixel(2, 2)


def differs(c):
    return sum(abs(a - b) for a, b in zip(c, background)) > 40


def box(cx, cy, r):
    xs = range(max(0, int(cx) - r), min(width, int(cx) + r + 1))
    ys = range(max(0, int(cy) - r), min(height, int(cy) + r + 1))
    return [pixel(x, y) for y in ys for x in xs]


body = names[bird + ".Body"]
bx, by = project(world_at(body, t)[0], t)
ox, oy = project(world_at(body, t_other)[0], t)
here = sum(differs(c) for c in box(bx, by, 4))
there = sum(differs(c) for c in box(ox, oy, 4))
sample = [pixel(x, y) for y in range(0, height, 7) for x in range(0, width, 7)]
bg_share = sum(not differs(c) for c in sample) / len(sample)
print("web-check: bird at (%.1f, %.1f) px: %d of 81 pixels bird-coloured; at its t=%.2f s place "
      "(%.1f, %.1f): %d; background %.1f%% of the page" %
      (bx, by, here, t_other, ox, oy, there, 100 * bg_share))
ok = 0 <= bx < width and 0 <= by < height and here >= 20 and there == 0 and bg_share > 0.8
sys.exit(0 if ok else 1)
