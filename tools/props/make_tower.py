#!/usr/bin/env python3
"""Writes the stone tower of scenes/pigeon_tower.toml as binary glTF (docs/gltf.md, props).

    python3 tools/props/make_tower.py OUT.glb [--no-texture] [--post]

A 12 m round tower (radius 2 m) in glTF's axes (+Y up, metres, base at y = 0): a shaft of
courses, a ledge ring at the top a pigeon can land on, and twelve merlons round its rim.
The shaft carries a brick baseColorTexture (a PNG in the GLB's buffer, TEXCOORD_0); the ledge
and merlons are plain stone by baseColorFactor and COLOR_0. Made by this script, byte for
byte the same each run (the build runs it; no binary is committed).

--post writes the perch of scenes/takeoff_landing.toml instead: the same shaft and flat
top as a 1.5 m wooden post (radius 0.1 m, a 0.14 m cap 3 cm thick, no merlons, untextured).
"""
import json
import math
import struct
import sys
import zlib

SIDES = 32          # the shaft's facets
RADIUS = 2.0        # metres
HEIGHT = 12.0
LEDGE_R = 2.6       # the ledge ring's outer radius
LEDGE_H = 0.3       # its thickness
MERLONS = 12
MERLON_H = 0.8


def brick_png(w=128, h=64):
    """A running-bond brick texture in sRGB, as PNG bytes (4 rows of bricks, 4 per row)."""
    rows = []
    for y in range(h):
        row = bytearray([0])  # filter: none
        course = y // 16
        for x in range(w):
            xs = (x + (16 if course % 2 else 0)) % w
            brick = xs // 32
            mortar = y % 16 < 2 or xs % 32 < 2
            if mortar:
                rgb = (200, 196, 186)
            else:
                # each brick its own shade, from a hash of its row and column
                k = (course * 7 + brick * 13) % 5
                rgb = (150 + 12 * k, 70 + 6 * k, 50 + 4 * k)
            row += bytes(rgb)
        rows.append(bytes(row))
    raw = b"".join(rows)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(
            ">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) +
            chunk(b"IEND", b""))


class Mesh:
    def __init__(self):
        self.p, self.n, self.c, self.uv, self.i = [], [], [], [], []

    def vertex(self, p, n, c, uv=(0.0, 0.0)):
        self.p.append(p)
        self.n.append(n)
        self.c.append(c)
        self.uv.append(uv)
        return len(self.p) - 1

    def quad(self, a, b, c, d):  # counter-clockwise seen from outside
        self.i += [a, b, c, a, c, d]


def shaft():
    m = Mesh()
    for k in range(SIDES):
        a0, a1 = 2 * math.pi * k / SIDES, 2 * math.pi * (k + 1) / SIDES
        am = (a0 + a1) / 2
        n = (math.sin(am), 0.0, math.cos(am))
        # u runs 6 bricks round the tower per texture repeat, v one repeat per 2 m
        u0, u1 = 8.0 * k / SIDES, 8.0 * (k + 1) / SIDES
        corners = []
        for a, u in ((a0, u0), (a1, u1)):
            for y in (0.0, HEIGHT):
                corners.append(m.vertex((RADIUS * math.sin(a), y, RADIUS * math.cos(a)), n,
                                        (1.0, 1.0, 1.0), (u, y / 2.0)))
        b0, t0, b1, t1 = corners
        m.quad(b0, b1, t1, t0)
    return m


def box(m, centre, half, colour, yaw):
    """An axis box turned by `yaw` about +Y, faces counter-clockwise from outside."""
    cy, sy = math.cos(yaw), math.sin(yaw)

    def turn(v):
        return (cy * v[0] + sy * v[2], v[1], -sy * v[0] + cy * v[2])

    faces = [((1, 0, 0), (0, 1, 0), (0, 0, 1)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
             ((0, 1, 0), (0, 0, 1), (1, 0, 0)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
             ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (0, 1, 0), (1, 0, 0))]
    for n, s, t in faces:
        q = []
        for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            v = tuple((n[j] + a * s[j] + b * t[j]) * half[j] for j in range(3))
            w = turn(v)
            q.append(m.vertex(tuple(centre[j] + w[j] for j in range(3)), turn(n), colour))
        m.quad(*q)


def stone():
    """The ledge ring (a flat-topped annulus) and the merlons on it."""
    m = Mesh()
    grey = (0.62, 0.6, 0.56)
    top, bottom = HEIGHT + LEDGE_H, HEIGHT
    for k in range(SIDES):
        a0, a1 = 2 * math.pi * k / SIDES, 2 * math.pi * (k + 1) / SIDES
        s0, c0, s1, c1 = math.sin(a0), math.cos(a0), math.sin(a1), math.cos(a1)
        # top: centre fan as quads from r = 0 (the tower is closed at the top)
        up = (0.0, 1.0, 0.0)
        q = [m.vertex((0, top, 0), up, grey), m.vertex((LEDGE_R * s0, top, LEDGE_R * c0), up, grey),
             m.vertex((LEDGE_R * s1, top, LEDGE_R * c1), up, grey)]
        m.i += q
        down = (0.0, -1.0, 0.0)
        q = [m.vertex((RADIUS * s0, bottom, RADIUS * c0), down, grey),
             m.vertex((RADIUS * s1, bottom, RADIUS * c1), down, grey),
             m.vertex((LEDGE_R * s1, bottom, LEDGE_R * c1), down, grey),
             m.vertex((LEDGE_R * s0, bottom, LEDGE_R * c0), down, grey)]
        m.i += [q[0], q[3], q[2], q[0], q[2], q[1]]
        am = (a0 + a1) / 2
        n = (math.sin(am), 0.0, math.cos(am))
        q = [m.vertex((LEDGE_R * s0, bottom, LEDGE_R * c0), n, grey),
             m.vertex((LEDGE_R * s1, bottom, LEDGE_R * c1), n, grey),
             m.vertex((LEDGE_R * s1, top, LEDGE_R * c1), n, grey),
             m.vertex((LEDGE_R * s0, top, LEDGE_R * c0), n, grey)]
        m.quad(*q)
    for k in range(MERLONS):
        a = 2 * math.pi * (k + 0.5) / MERLONS
        r = LEDGE_R - 0.2
        shade = 0.5 + 0.04 * (k % 3)
        box(m, (r * math.sin(a), top + MERLON_H / 2, r * math.cos(a)), (0.45, MERLON_H / 2, 0.15),
            (shade, shade * 0.97, shade * 0.92), a)
    return m


def pad4(b, fill=b"\0"):
    return b + fill * (-len(b) % 4)


def make_post():
    """The tower's shapes at a post's size (module constants, read when the meshes are made)."""
    global SIDES, RADIUS, HEIGHT, LEDGE_R, LEDGE_H, MERLONS
    SIDES, RADIUS, HEIGHT, LEDGE_R, LEDGE_H, MERLONS = 16, 0.1, 1.5, 0.14, 0.03, 0


def write_glb(path, texture, name="tower", wall_colour=(0.62, 0.34, 0.26)):
    buf = bytearray()
    views, accessors = [], []

    def add(data, target=None):
        nonlocal buf
        buf = bytearray(pad4(bytes(buf)))
        view = {"buffer": 0, "byteOffset": len(buf), "byteLength": len(data)}
        if target:
            view["target"] = target
        buf += data
        views.append(view)
        return len(views) - 1

    def accessor(values, kind, comp=5126, target=34962, bounds=False):
        width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3}[kind]
        flat = [x for v in values for x in (v if width > 1 else (v,))]
        fmt = "<%d%s" % (len(flat), "f" if comp == 5126 else "I")
        a = {"bufferView": add(struct.pack(fmt, *flat), target), "componentType": comp,
             "count": len(values), "type": kind}
        if bounds:
            a["min"] = [min(v[j] for v in values) for j in range(width)]
            a["max"] = [max(v[j] for v in values) for j in range(width)]
        accessors.append(a)
        return len(accessors) - 1

    def primitive(m, material, uv):
        attrs = {"POSITION": accessor(m.p, "VEC3", bounds=True), "NORMAL": accessor(m.n, "VEC3"),
                 "COLOR_0": accessor(m.c, "VEC3")}
        if uv:
            attrs["TEXCOORD_0"] = accessor(m.uv, "VEC2")
        return {"attributes": attrs, "indices": accessor(m.i, "SCALAR", 5125, 34963),
                "material": material}

    walls = {"name": "brick", "pbrMetallicRoughness": {
        "baseColorFactor": [1, 1, 1, 1] if texture else list(wall_colour) + [1],
        "metallicFactor": 0.0, "roughnessFactor": 0.9}}
    if texture:
        walls["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
    materials = [walls, {"name": "stone", "pbrMetallicRoughness": {
        "baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0.0, "roughnessFactor": 0.8}}]
    prims = [primitive(shaft(), 0, texture), primitive(stone(), 1, False)]
    doc = {"asset": {"version": "2.0", "generator": "wingbeat tools/props/make_tower.py"},
           "scene": 0, "scenes": [{"name": name, "nodes": [0]}],
           "nodes": [{"name": name, "mesh": 0}],
           "meshes": [{"name": name, "primitives": prims}], "materials": materials,
           "accessors": accessors, "bufferViews": views}
    if texture:
        doc["images"] = [{"name": "bricks", "mimeType": "image/png",
                          "bufferView": add(brick_png())}]
        doc["samplers"] = [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}]
        doc["textures"] = [{"sampler": 0, "source": 0}]
    buf = bytearray(pad4(bytes(buf)))
    doc["buffers"] = [{"byteLength": len(buf)}]
    js = pad4(json.dumps(doc, separators=(",", ":"), sort_keys=True).encode(), b" ")
    body = (struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(buf), b"BIN\0") +
            bytes(buf))
    with open(path, "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    if "--post" in sys.argv[2:]:
        make_post()
        write_glb(sys.argv[1], False, "post", (0.36, 0.25, 0.16))
    else:
        write_glb(sys.argv[1], "--no-texture" not in sys.argv[2:])
