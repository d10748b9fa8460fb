#!/usr/bin/env bash
# The Khronos glTF-Validator (npm gltf-validator, tools/node) on the export of
# every scene in scenes/: 0 errors and 0 warnings each, in .glb; also .gltf
# and --samples-per-frame for one scene. Label real_tool: never skipped.
# murmuration (100 000 birds) is keyed at frames 1-2 without routes: its
# JSON (800 002 nodes, 820 017 channels in 100 animations of 1000 birds,
# 265.7 MB in all) is the same at any frame count; the whole clip would add
# 1.1 GB of keys and the routes 1.1 GB of lines. It costs about 50 s CPU to
# export (peak 4.0 GB) and 64 s CPU to validate (peak 5.3 GB, past node's
# default 4 GB heap: hence --max-old-space-size), docs/gltf.md.
# Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@"
validator=$src/tools/node/validate-gltf.mjs
[[ -d $src/tools/node/node_modules/gltf-validator ]] ||
  fail "gltf-validator is not installed: run tools/install-deps.sh"

files=()
for scene in "$src"/scenes/*.toml; do
  name=$(basename "$scene" .toml)
  [[ $name == murmuration ]] && continue
  "$bin" export "$scene" -o "$scratch/$name.glb" || fail "export of $name failed"
  files+=("$scratch/$name.glb")
done
"$bin" export "$src/scenes/fig5_2_natural.toml" -o "$scratch/fig5_2_natural.gltf" ||
  fail "export of fig5_2_natural.gltf failed"
"$bin" export "$src/scenes/turntable_sparrow.toml" -o "$scratch/sparrow_x8.glb" --samples-per-frame 8 ||
  fail "export with --samples-per-frame 8 failed"
"$bin" export "$src/scenes/fig5_2_natural.toml" -o "$scratch/bare.glb" --no-route --no-camera --frames 5 ||
  fail "export of a single frame failed"
files+=("$scratch/fig5_2_natural.gltf" "$scratch/sparrow_x8.glb" "$scratch/bare.glb")

node "$validator" "${files[@]}" >"$scratch/report.txt" 2>&1 || fail "validator found problems"
cat "$scratch/report.txt"
clean=$(grep -c ': 0 errors, 0 warnings' "$scratch/report.txt")
((clean == ${#files[@]})) || fail "$clean of ${#files[@]} files validate clean"

"$bin" export "$src/scenes/murmuration.toml" -o "$scratch/murmuration.glb" --frames 1-2 --no-route \
  2>"$scratch/murmuration.log" || fail "export of murmuration failed: $(tail -n 1 "$scratch/murmuration.log")"
node --max-old-space-size=8192 "$validator" "$scratch/murmuration.glb" >"$scratch/murmuration.txt" 2>&1 ||
  fail "validator found problems in murmuration (or ran out of memory): $(head -n 3 "$scratch/murmuration.txt")"
cat "$scratch/murmuration.txt"
grep -q ': 0 errors, 0 warnings' "$scratch/murmuration.txt" || fail "murmuration does not validate clean"
# All 100 000 birds, an animation per 1000 of them.
grep -q ', 100 animations$' "$scratch/murmuration.txt" || fail "murmuration: not 100 animations"
rm -f "$scratch/murmuration.glb"
finish gltf_validator "$((clean + 1)) of $((${#files[@]} + 1)) files clean (murmuration's 100 000 birds too)"
