#!/usr/bin/env bash
# `mesh = "file.glb"`: a user's bird. Round trip: a procedural gull exported
# and imported renders as the procedural one within the reference thresholds.
# Bad files (made here from a good export) exit 2 with one line naming
# scene:line:col, the key and the file, and write nothing.
# Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@" out
cd "$scratch" || exit 1

cat >proc.toml <<'TOML'
[clip]
fps = 24
frames = 12
[[bird]]
name = "gull"
species = "gull"
speed = 12
route = [[0, 2, 0], [10, 6, 0], [20, 6, 0], [30, 2, 0]]
[camera]
mode = "follow"
offset = [-3.5, 0.5, 1.5]
fov = 35
[render]
resolution = [192, 108]
spp = 4
isa = "avx2"
TOML
"$bin" export proc.toml --no-route --no-camera --frames 1 -o gull.glb || fail "export of the gull failed"
"$bin" export proc.toml --no-route --no-camera --frames 1 -o gull.gltf || fail "export of the gull failed"
sed 's/^species = "gull"/species = "gull"\nmesh = "gull.glb"/' proc.toml >user.toml
"$bin" render proc.toml --frames 7 --out "$scratch/out/proc.####.png" --quiet || fail "procedural render failed"
"$bin" render user.toml --frames 7 --out "$scratch/out/user.####.png" --quiet || fail "render of the imported gull failed"
read -ra thresholds <<<"$(grep -v '^#' "$src/tests/references/thresholds.txt" | tr '\n' ' ')"
"$bin" compare out/proc.0007.png out/user.0007.png "${thresholds[@]}" >compare.txt
rc=$?
((rc <= 1)) || fail "imported gull differs from the procedural one: $(cat compare.txt)"
roundtrip=$(grep -E 'over 0.004' compare.txt | head -n 1 | sed 's/^ *//')

# baseColorTexture on a bird: the gull's Body and wings painted with blue and
# yellow stripes (a PNG in a data URI, TEXCOORD_0 from each vertex's x, z).
python3 - <<'PY'
import base64, json, struct, zlib
g = json.load(open("gull.gltf"))
buf = bytearray(base64.b64decode(g["buffers"][0]["uri"].split(",", 1)[1]))
def png(w, h, pixel):
    raw = b"".join(b"\0" + bytes(c for x in range(w) for c in pixel(x, y)) for y in range(h))
    chunk = lambda k, d: struct.pack(">I", len(d)) + k + d + struct.pack(">I", zlib.crc32(k + d))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
stripes = png(16, 16, lambda x, y: (30, 60, 220) if (x // 4) % 2 else (240, 200, 20))
def uv_accessor(pos):
    a = g["accessors"][pos]; v = g["bufferViews"][a["bufferView"]]
    off = v.get("byteOffset", 0) + a.get("byteOffset", 0)
    uvs = b""
    for i in range(a["count"]):
        x, y, z = struct.unpack_from("<3f", buf, off + 12 * i)
        uvs += struct.pack("<2f", x * 4, z * 4)
    while len(buf) % 4: buf.append(0)
    g["bufferViews"].append({"buffer": 0, "byteOffset": len(buf), "byteLength": len(uvs)})
    buf.extend(uvs)
    g["accessors"].append({"bufferView": len(g["bufferViews"]) - 1, "componentType": 5126,
                           "count": a["count"], "type": "VEC2"})
    return len(g["accessors"]) - 1
g["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(stripes).decode()}]
g["textures"] = [{"source": 0}]
for mesh in g["meshes"]:
    if mesh["name"].split(".")[-1] not in ("Body", "LeftArm1", "RightArm1"): continue
    prim = mesh["primitives"][0]
    prim["attributes"]["TEXCOORD_0"] = uv_accessor(prim["attributes"]["POSITION"])
    g["materials"][prim["material"]]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
g["buffers"][0] = {"byteLength": len(buf),
                   "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(buf)).decode()}
json.dump(g, open("striped.gltf", "w"))
g["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(b"not an image").decode()}]
json.dump(g, open("badimage.gltf", "w"))
PY
sed 's/^species = "gull"/species = "gull"\nmesh = "striped.gltf"/' proc.toml >striped.toml
"$bin" render striped.toml --frames 7 --out "$scratch/out/striped.####.png" --quiet 2>striped.err ||
  fail "render of the striped gull failed: $(cat striped.err)"
[[ -s striped.err ]] && fail "warnings for the striped gull: $(cat striped.err)"
"$bin" compare out/user.0007.png out/striped.0007.png --fail 0.1 --failpercent 0.5 >striped.txt
(($? == 2)) || fail "the stripes change under 0.5% of the frame: $(cat striped.txt)"
striped=$(grep -E 'over 0.1 \(--fail\)' striped.txt | sed 's/^ *//')
"$bin" export striped.toml --no-route --no-camera --frames 1 -o striped_out.glb ||
  fail "export of the striped gull failed"
sed 's/^species = "gull"/species = "gull"\nmesh = "striped_out.glb"/' proc.toml >again.toml
"$bin" render again.toml --frames 7 --out "$scratch/out/again.####.png" --quiet ||
  fail "render of the re-imported striped gull failed"
"$bin" compare out/striped.0007.png out/again.0007.png "${thresholds[@]}" >again.txt
(($? <= 1)) || fail "the striped gull, exported and imported again, differs: $(cat again.txt)"

# Bad files, each from the good .gltf.
python3 - <<'PY'
import base64, json, struct
g = json.load(open("gull.gltf"))
def save(name, doc):
    json.dump(doc, open(name, "w"))
def copy():
    return json.loads(json.dumps(g))
d = copy()
for n in d["nodes"]:
    if n.get("name") == "gull.LeftArm2": n["name"] = "gull.LWing"
save("nopart.gltf", d)
d = copy()
d["meshes"][0]["primitives"][0]["mode"] = 1
save("lines.gltf", d)
d = copy()
d["buffers"][0]["uri"] = "missing.bin"
save("nobuffer.gltf", d)
for name, value in (("nan.gltf", float("nan")), ("huge.gltf", 1e30)):
    d = copy()
    buf = bytearray(base64.b64decode(d["buffers"][0]["uri"].split(",", 1)[1]))
    acc = d["accessors"][d["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]
    off = d["bufferViews"][acc["bufferView"]].get("byteOffset", 0)
    struct.pack_into("<f", buf, off, value)
    d["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(bytes(buf)).decode()
    save(name, d)
PY
printf 'solid bird\nendsolid\n' >notgltf.glb
head -c 2000 gull.glb >truncated.glb
truncate -s 70M big.glb

refused() {  # file, expected text
  local file=$1 expect=$2
  sed "s/^species = \"gull\"/species = \"gull\"\nmesh = \"$file\"/" proc.toml >bad.toml
  expect_bad_line "$expect" "$bin" render bad.toml --frames 1 --out "$work/f.####.png" --quiet
  [[ "$err" == "bad.toml:7:8: error: bird[0].mesh: $file: "* ]] ||
    fail "$file: expected 'bad.toml:7:8: error: bird[0].mesh: $file: ...$expect...', got: $err"
}
refused nopart.gltf "no node or joint named LeftArm2 (found: gull, gull.Body, gull.Head,"
refused lines.gltf "only triangles (mode 4) are read"
refused nobuffer.gltf "missing.bin"
refused nan.gltf "lies at nan m"
refused huge.gltf "beyond the 1000 m a bird may span"
refused notgltf.glb "not a glTF file"
refused truncated.glb ""
refused big.glb "over the limit of 67108864"
refused nothere.glb "no such file"
refused badimage.gltf "texture 0: baseColorTexture image: neither PNG nor JPEG"

finish gltf_import "round trip: $roundtrip; stripes: $striped"
