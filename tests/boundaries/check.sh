#!/usr/bin/env bash
# Module boundaries (CMakeLists.txt, wingbeat_module): a module's sources see
# only its own include folder, so an include of a module it does not link
# must fail to compile, and one of a module it links must compile.
#   check.sh CXX MODULES_DIR
set -uo pipefail
cxx=$1 modules=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0

# try MODULE HEADER EXPECT: compile `#include "HEADER"` as MODULE's sources
# are compiled; EXPECT is "ok" or "missing" (no such file: the boundary).
try() {
  local module=$1 header=$2 expect=$3
  printf '#include "%s"\nint main() { return 0; }\n' "$header" > "$tmp/t.cpp"
  if "$cxx" -std=c++20 -fsyntax-only -isystem /usr/include/Imath -I "$modules/$module" \
       "$tmp/t.cpp" 2> "$tmp/err"; then
    got=ok
  elif grep -q "$header: No such file or directory" "$tmp/err"; then
    got=missing
  else
    got="other error: $(head -3 "$tmp/err")"
  fi
  if [ "$got" = "$expect" ]; then
    echo "ok: $module including $header: $got"
  else
    echo "FAIL: $module including $header: expected $expect, got $got"
    failed=1
  fi
}

# What each module links, it may include.
try render scene/scene_desc.h ok
try render frames/frame_image.h ok
try regress figure/canvas.h ok
try app render/world.h ok
try geometry motion/rig.h ok
# What it does not link, it may not.
try motion render/world.h missing
try motion geometry/bird_mesh.h missing
try geometry scene/scene_desc.h missing
try scene render/camera.h missing
try frames figure/canvas.h missing
try figure regress/compare.h missing
try render app/app.h missing
try render regress/compare.h missing
exit $failed
