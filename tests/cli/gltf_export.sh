#!/usr/bin/env bash
# `wingbeat export`: bad arguments exit 2 and write nothing; a good export is
# a binary glTF (or JSON glTF) file, written whole, of the sizes a flock's
# shared meshes imply. Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@" out
out=$work
scene=$src/scenes/fig5_2_natural.toml

# refused EXPECT export-arguments...: expect_bad_line on `wingbeat export`.
refused() { expect_bad_line "$1" "$bin" export "${@:2}"; }

refused "expected a .glb or .gltf" "$scene" -o "$out/a.obj"
refused "give -o" "$scene"
refused "expected a .html" "$scene" --html "$out/a.txt"
refused "is not a regular file" "$scene" -o "$out/a.glb" --vertices /dev/null
refused "--samples-per-frame: expected 1..64, got 0" "$scene" -o "$out/a.glb" --samples-per-frame 0
refused "--samples-per-frame: expected 1..64, got 65" "$scene" -o "$out/a.glb" --samples-per-frame 65
refused "--birds-per-animation: expected 0 (all in one) or more, got -1" "$scene" -o "$out/a.glb" --birds-per-animation -1
refused "--bird: no bird named or numbered 'crow'" "$scene" -o "$out/a.glb" --bird crow
refused "--frames:" "$scene" -o "$out/a.glb" --frames 1-100000
refused "no such file" "$src/scenes/nope.toml" -o "$out/a.glb"
printf '[[bird]]\nspecies = "dodo"\n' >"$scratch/bad.toml"
refused "bad.toml:2:" "$scratch/bad.toml" -o "$out/a.glb"

# A good export: GLB magic "glTF", version 2, the length field equal to the size.
rm -rf "$out" && mkdir -p "$out"
"$bin" export "$scene" -o "$out/f.glb" || fail "export to .glb failed"
if [[ -f $out/f.glb ]]; then
  magic=$(head -c 4 "$out/f.glb")
  [[ $magic == glTF ]] || fail "f.glb starts with '$magic', not glTF"
  length=$(od -An -tu4 -j8 -N4 "$out/f.glb" | tr -d ' ')
  [[ $length == $(stat -c %s "$out/f.glb") ]] || fail "GLB header says $length bytes, file has $(stat -c %s "$out/f.glb")"
fi
"$bin" export "$scene" -o "$out/f.gltf" || fail "export to .gltf failed"
grep -q '"asset":{"generator":"wingbeat' "$out/f.gltf" || grep -q '"generator":"wingbeat' "$out/f.gltf" ||
  fail "f.gltf has no wingbeat asset.generator"
grep -q '"uri":"data:application/octet-stream;base64,' "$out/f.gltf" || fail "f.gltf does not embed its buffer"
[[ -z $(find "$out" -name '.*tmp*') ]] || fail "temporaries left: $(find "$out" -name '.*tmp*')"

# A flock shares its meshes: 12 gulls cost far less than 12 times one gull.
"$bin" export "$src/scenes/flock.toml" -o "$out/one.glb" --bird 0 --no-route --no-camera --frames 1 ||
  fail "export of one flock bird failed"
"$bin" export "$src/scenes/flock.toml" -o "$out/all.glb" --no-route --no-camera --frames 1 ||
  fail "export of the flock failed"
one=$(stat -c %s "$out/one.glb" 2>/dev/null || echo 0)
all=$(stat -c %s "$out/all.glb" 2>/dev/null || echo 0)
((one > 0 && all < 2 * one)) || fail "flock of 12: $all bytes, one bird $one bytes (meshes not shared?)"

finish gltf_export "one bird $one B, flock of 12 $all B"
