#!/usr/bin/env bash
# The Khronos glTF-Validator (npm gltf-validator, tools/node) on the export of
# every scene in scenes/ but murmuration (below): 0 errors and 0 warnings
# each, in .glb; also .gltf and --samples-per-frame for one scene. Label
# real_tool: never skipped.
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
  # 100 000 birds: even keyed at two frames without routes the export is
  # 267 MB (800 002 nodes, 820 017 channels) and 6.8 GB to write, and the
  # validator's time grows faster than the bird count (10 000 birds 19 s CPU,
  # 20 000 over 63 s; 100 000 unfinished after 4.5 min CPU): docs/gltf.md.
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
finish gltf_validator "$clean of ${#files[@]} files clean"
