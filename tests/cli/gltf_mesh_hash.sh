#!/usr/bin/env bash
# A frame depends on the mesh files its scene names, not only on the TOML:
# `wingbeat check` (and so `render --resume`) calls a frame made before a
# bird's .glb, a prop's .glb or a .gltf's external .bin was edited "with
# other settings", and the frames of unchanged files whole.
# Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
bin=$1 src=$2 scratch=$3
source "$(dirname "$0")/lib/setup.sh"
fresh_scratch "$scratch" out
cd "$scratch" || exit 1
write_clip_scene proc.toml 4 "64, 36" 1
"$bin" export proc.toml --no-route --no-camera --frames 1 -o gull.glb || fail "export failed"
"$bin" export proc.toml --no-route --no-camera --frames 1 -o gull.gltf || fail "export failed"
# The .gltf's buffer moved out of its data: URI into gull.bin beside it.
python3 - <<'PY' || fail "could not split gull.gltf"
import base64, json
d = json.load(open("gull.gltf"))
uri = d["buffers"][0]["uri"]
open("gull.bin", "wb").write(base64.b64decode(uri.split(",", 1)[1]))
d["buffers"][0]["uri"] = "gull.bin"
json.dump(d, open("gull.gltf", "w"))
PY
sed 's/^\[\[bird\]\]/[[bird]]\nmesh = "gull.glb"/' proc.toml >bird.toml
sed 's/^\[\[bird\]\]/[[bird]]\nmesh = "gull.gltf"/' proc.toml >split.toml
printf '[[prop]]\nmesh = "tower.glb"\nposition = [15, 0, 5]\n' | cat proc.toml - >prop.toml
cp gull.glb tower.glb
for s in bird split prop; do
  "$bin" render $s.toml --frames 1-2 --out "$scratch/out/$s.####.png" --quiet || fail "$s: render failed"
  "$bin" check "out/$s.####.png" --scene $s.toml --frames 1-2 >$s.before ||
    fail "$s: frames of unchanged files are not whole: $(cat $s.before)"
done
# Edit each file: one float of the buffer (a vertex colour's last byte).
python3 - <<'PY' || fail "could not edit the files"
for name in ("gull.glb", "gull.bin", "tower.glb"):
    b = bytearray(open(name, "rb").read())
    b[-5] ^= 0x01
    open(name, "wb").write(b)
PY
report=""
for s in bird split prop; do
  "$bin" check "out/$s.####.png" --scene $s.toml --frames 1-2 >$s.after
  rc=$?
  ((rc != 0)) || fail "$s: the mesh file changed but check calls the frames whole: $(cat $s.after)"
  grep -q 'frame 1: other-settings .*scene hash' $s.after ||
    fail "$s: check does not say the frames are of other settings: $(cat $s.after)"
  report+="$s: $(tail -n 1 $s.after | sed 's/; to render.*//'); "
done
finish gltf_mesh_hash "${report%; }"
