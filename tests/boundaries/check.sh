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

# MODULE:HEADER pairs. What a module links, it may include:
allowed="render:scene/scene_desc.h render:frames/frame_image.h regress:figure/canvas.h
  app:render/world.h geometry:motion/rig.h"
# what it does not link, it may not.
forbidden="motion:render/world.h motion:geometry/bird_mesh.h geometry:scene/scene_desc.h
  scene:render/camera.h frames:figure/canvas.h figure:regress/compare.h render:app/app.h
  render:regress/compare.h"
for pair in $allowed; do try "${pair%%:*}" "${pair#*:}" ok; done
for pair in $forbidden; do try "${pair%%:*}" "${pair#*:}" missing; done
exit $failed
