#!/usr/bin/env bash
# The fanned tail in the export (issue 12, the fans of issue 14): the pigeon
# of scenes/takeoff_landing.toml at cruise (frame 100, 20.8°) and in the
# landing flare (frames 170, 175, 180: 36° to 50°), exported rigid and
# --skinned, validates with 0 errors and 0 warnings, and Blender, importing
# it headless and playing the tail's morph targets as shape keys, puts every
# tail vertex where wingbeat's renderer draws it (`export --vertices`)
# within 1e-5 m; with the shape keys muted the same check is centimetres
# off, so it sees the fan. Label real_tool: never skipped.
# Arguments: binary, source dir, scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@"
cd "$scratch" || exit 1
need_tool blender node

scene=$src/scenes/takeoff_landing.toml
frames=100,170,175,180
"$bin" motion "$scene" --csv record.csv --frames 180 || fail "motion of the landing failed"
spread=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "tail_spread_deg") c = i }
                  NR == 2 { print $c }' record.csv)
awk -v s="$spread" 'BEGIN { exit !(s >= 45) }' || fail "the flare's tail spread is $spread°, not large"
"$bin" export "$scene" --frames "$frames" -o rigid.glb --vertices drawn.csv ||
  fail "export of the landing failed"
"$bin" export "$scene" --frames "$frames" -o skinned.glb --skinned || fail "skinned export failed"
node "$src/tools/node/validate-gltf.mjs" rigid.glb skinned.glb >validate.txt 2>&1 ||
  fail "validator: $(cat validate.txt)"
(($(grep -c ': 0 errors, 0 warnings' validate.txt) == 2)) || fail "validator: $(cat validate.txt)"

# The skinned mesh has a primitive per part, Body, Head, Tail, ...: the
# tail's vertices follow Body's and Head's in Blender's mesh.
keys=$(tr ',' '\n' <<<"$frames" | wc -l)
first=$(awk -F, -v k="$keys" '$2 == "Body" || $2 == "Head" { ++n } END { print n / k }' drawn.csv)
report="tail spread $spread° at frame 180"
check() {  # check LABEL FILE OBJECT [FIRST]
  timeout 300 blender -b --factory-startup -noaudio --python-exit-code 1 \
    -P "$src/tests/gltf/blender_vertex_check.py" -- "$2" drawn.csv 24 "$3" pigeon Tail 1e-5 ${4:-} \
    >"$1.log" 2>&1 || fail "$1: Blender's tail differs: $(grep -E 'blender-|differs|Error' "$1.log")"
  local line muted
  line=$(grep '^blender-vertices:' "$1.log") muted=$(grep '^without' "$1.log")
  awk -v m="${muted##* max }" 'BEGIN { exit !(m + 0 > 0.01) }' ||
    fail "$1: with the shape keys muted the tail is still in place ($muted): no fan to see"
  echo "$1: $line; $muted"
  report+="; $1 ${line#blender-vertices: }, $muted"
}
check rigid rigid.glb pigeon.Tail
check skinned skinned.glb pigeon.skinned "$first"
finish gltf_blender_tail "$report"
