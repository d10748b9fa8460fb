#!/usr/bin/env bash
# The Khronos glTF-Validator on the export of scenes/murmuration.toml, the
# one scene cli.gltf_validator leaves to this test: all 100 000 birds (800 000
# nodes, ~820 000 channels) keyed at frames 1 and 2, without the routes
# (100 000 route lines would be 80 % of the bytes): 0 errors, 0 warnings.
# Over the whole clip (96 frames) the keys would add about 1.1 GB; the JSON,
# a few hundred bytes a node, channel and accessor, is the same at any frame
# count, so two frames check every object the full export has. Labels real_tool
# and large (minutes and several GB, like reference.scene.murmuration): run
# alone, never skipped. Arguments: binary, source dir, scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@"
need_tool node
[[ -d $src/tools/node/node_modules/gltf-validator ]] ||
  fail "gltf-validator is not installed: run tools/install-deps.sh"

"$bin" export "$src/scenes/murmuration.toml" --frames 1-2 --no-route -o "$scratch/murmuration.glb" \
  2>"$scratch/export.err" || fail "export of murmuration failed: $(tail -n 2 "$scratch/export.err")"
size=$(stat -c %s "$scratch/murmuration.glb")
node --max-old-space-size=12288 "$src/tools/node/validate-gltf.mjs" "$scratch/murmuration.glb" \
  >"$scratch/report.txt" 2>&1 || fail "validator found problems: $(head -n 5 "$scratch/report.txt")"
cat "$scratch/report.txt"
grep -q ': 0 errors, 0 warnings' "$scratch/report.txt" || fail "not clean: $(head -n 1 "$scratch/report.txt")"
finish gltf_validator_murmuration "$size bytes, $(head -n 1 "$scratch/report.txt")"
