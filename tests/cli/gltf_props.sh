#!/usr/bin/env bash
# `[[prop]] mesh = "tower.glb"`: static glTF scenery. The tower of
# scenes/pigeon_tower.toml (tools/props/make_tower.py) rendered beside a bird
# covers its share of the frame; `export` writes it back out as a node at the
# scene's placement with the file's triangles; bad prop files exit 2 with one
# line naming scene:line:col, the key and the file, and write nothing.
# Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@" out
cd "$scratch" || exit 1
python3 "$src/tools/props/make_tower.py" tower.glb || fail "make_tower.py failed"
python3 "$src/tools/props/make_tower.py" plain.glb --no-texture || fail "make_tower.py failed"

cat >bare.toml <<'TOML'
[clip]
fps = 24
frames = 4
[[bird]]
name = "pigeon"
species = "pigeon"
speed = 7
route = [[-6, 9, 6], [-2, 10, 6], [2, 10, 6], [6, 9, 6]]
[camera]
mode = "fixed"
position = [0, 7, 22]
look_at = [0, 7, 0]
fov = 45
[sun]
elevation = 35
azimuth = 60
[render]
resolution = [192, 108]
spp = 4
isa = "avx2"
TOML
{
  cat bare.toml
  printf '[[prop]]\nname = "tower"\nmesh = "tower.glb"\nposition = [1, 0, -2]\nrotation = [0, 30, 0]\nscale = [1, 0.75, 1]\n'
} >prop.toml
"$bin" render bare.toml --frames 2 --out "$scratch/out/bare.####.png" --quiet 2>bare.err ||
  fail "render without the prop failed: $(cat bare.err)"
"$bin" render prop.toml --frames 2 --out "$scratch/out/prop.####.png" --quiet 2>prop.err ||
  fail "render with the prop failed: $(cat prop.err)"
# The tower (4 m wide, 9 m of shaft at 24 m) covers about 6% of the frame;
# its shadow falls on the ground beside it. A pixel changes by over 0.1.
"$bin" compare out/bare.0002.png out/prop.0002.png --fail 0.1 --failpercent 5 >changed.txt
(($? == 2)) || fail "the tower changes under 5% of the frame: $(cat changed.txt)"
changed=$(grep -E 'over 0.1 \(--fail\)' changed.txt | sed 's/^ *//')
[[ -s prop.err ]] && fail "warnings for the tower: $(cat prop.err)"
# The bricks: the tower's baseColorTexture (a PNG in its buffer) against the
# same tower without it, coloured by its base colour alone.
sed 's/^mesh = "tower.glb"/mesh = "plain.glb"/' prop.toml >plain.toml
"$bin" render plain.toml --frames 2 --out "$scratch/out/plain.####.png" --quiet ||
  fail "render of the untextured tower failed"
"$bin" compare out/plain.0002.png out/prop.0002.png --fail 0.1 --failpercent 1 >bricks.txt
(($? == 2)) || fail "the brick texture changes under 1% of the frame: $(cat bricks.txt)"
bricks=$(grep -E 'over 0.1 \(--fail\)' bricks.txt | sed 's/^ *//')
"$bin" render prop.toml --frames 2 --threads 1 --out "$scratch/out/one.####.png" --quiet 2>/dev/null ||
  fail "one-thread render failed"
cmp -s out/prop.0002.png out/one.0002.png || fail "the prop render differs with 1 and 2 threads"

"$bin" export prop.toml -o flight.glb 2>export.err || fail "export failed: $(cat export.err)"
python3 - "$scratch/tower.glb" "$scratch/flight.glb" <<'PY' || fail "the exported prop is wrong"
import json, math, struct, sys
def doc(path):
    b = open(path, "rb").read()
    n = struct.unpack_from("<I", b, 12)[0]
    return json.loads(b[20:20 + n])
tower, flight = doc(sys.argv[1]), doc(sys.argv[2])
def triangles(d, mesh):
    return sum(d["accessors"][p["indices"]]["count"] // 3 for p in d["meshes"][mesh]["primitives"])
node = [n for n in flight["nodes"] if n.get("name") == "tower"]
assert len(node) == 1, "no node named tower"
node = node[0]
assert node["translation"] == [1, 0, -2], node
h = math.radians(30) / 2
assert all(abs(a - b) < 1e-12 for a, b in zip(node["rotation"], [0, math.sin(h), 0, math.cos(h)])), node
assert node["scale"] == [1, 0.75, 1], node
want, got = triangles(tower, 0), triangles(flight, node["mesh"])
assert want == got, f"{got} triangles exported, the file has {want}"
assert node in [flight["nodes"][i] for i in flight["scenes"][0]["nodes"]], "tower not in the scene"
# The texture goes out as it came in: the same PNG bytes, TEXCOORD_0 on the shaft.
def image_bytes(path, d):
    b = open(path, "rb").read()
    n = struct.unpack_from("<I", b, 12)[0]
    binary = b[20 + n + 8:]
    v = d["bufferViews"][d["images"][0]["bufferView"]]
    return binary[v.get("byteOffset", 0):v.get("byteOffset", 0) + v["byteLength"]]
assert image_bytes(sys.argv[1], tower) == image_bytes(sys.argv[2], flight), "texture bytes differ"
shaft = flight["meshes"][node["mesh"]]["primitives"][0]
assert "TEXCOORD_0" in shaft["attributes"], shaft
assert flight["materials"][shaft["material"]]["pbrMetallicRoughness"]["baseColorTexture"]["index"] == 0
print(f"exported prop: {got} triangles, placement kept, texture kept")
PY

# Bad prop files.
printf 'solid tower\nendsolid\n' >notgltf.glb
head -c 3000 tower.glb >truncated.glb
truncate -s 70M big.glb
python3 - <<'PY'
import json, struct
b = open("tower.glb", "rb").read()
n = struct.unpack_from("<I", b, 12)[0]
d = json.loads(b[20:20 + n])
d["meshes"][0]["primitives"][1]["mode"] = 1
d["buffers"][0]["uri"] = "tower.bin"
open("tower.bin", "wb").write(b[20 + n + 8:])
json.dump(d, open("lines.gltf", "w"))
PY
refused() {  # file, expected text
  local file=$1 expect=$2
  sed "s/^mesh = \"tower.glb\"/mesh = \"$file\"/" prop.toml >bad.toml
  local args
  for args in "render bad.toml --frames 1 --out $work/f.####.png --quiet" "export bad.toml -o $work/f.glb"; do
    # shellcheck disable=SC2086  # $args: the command's words, none with spaces
    expect_bad_line "$expect" "$bin" $args
    [[ "$err" == "bad.toml:23:8: error: prop[0].mesh: $file: "* ]] ||
      fail "${args%% *} $file: expected 'bad.toml:23:8: error: prop[0].mesh: $file: ...$expect...', got: $err"
  done
}
refused notgltf.glb "not a glTF file"
refused truncated.glb ""
refused big.glb "over the limit of 67108864"
refused lines.gltf "mesh 'tower' primitive 1: primitive mode 1; only triangles (mode 4) are read"
refused nothere.glb "no such file"

finish gltf_props "tower: $changed; bricks: $bricks"
