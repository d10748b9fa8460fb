#!/usr/bin/env bash
# `wingbeat export --html`: the self-contained three.js page, opened from disk
# in headless Chromium (a fresh profile, no network), shows the bird where the
# exported camera projects it, and nothing where it flew a second later.
# Label real_tool: never skipped. Arguments: binary, source dir, scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@"
need_tool chromium

# A gull crossing a fixed camera's view left to right, 12 m/s.
cat >"$scratch/cross.toml" <<'TOML'
[clip]
fps = 24
frames = 48
[[bird]]
name = "gull"
species = "gull"
speed = 12
route = [[-12, 5, 0], [-4, 5, 0], [4, 5, 0], [12, 5, 0]]
[camera]
mode = "fixed"
position = [0, 5.5, 12]
look_at = [0, 5, 0]
fov = 50
[render]
resolution = [640, 360]
TOML
"$bin" export "$scratch/cross.toml" --no-route -o "$scratch/cross.gltf" --html "$scratch/cross.html" ||
  fail "export --html failed"
size=$(stat -c %s "$scratch/cross.html" 2>/dev/null || echo 0)
grep -q 'src=\|href="http' "$scratch/cross.html" && fail "the page refers to outside files"

checks=()
for pair in "0.5 1.5" "1.5 0.5"; do
  read -r t other <<<"$pair"
  shot=$scratch/shot_$t.png
  profile=$(mktemp -d "$scratch/profile.XXXXXX")
  timeout 120 /usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-background-networking \
    --disable-component-update --disable-sync --no-first-run --user-data-dir="$profile" \
    --enable-unsafe-swiftshader --hide-scrollbars --virtual-time-budget=20000 \
    --screenshot="$shot" --window-size=640,360 "file://$scratch/cross.html#t=$t&noui" \
    >"$scratch/chromium_$t.log" 2>&1 || fail "chromium failed at t=$t: $(tail -n 3 "$scratch/chromium_$t.log")"
  line=$(python3 "$src/tests/gltf/web_check.py" "$scratch/cross.gltf" "$shot" "$t" gull "$other")
  rc=$?
  echo "t=$t: $line"
  ((rc == 0)) || fail "t=$t: the screenshot does not show the bird where the camera puts it: $line"
  checks+=("t=$t ${line#web-check: }")
done
finish gltf_web "page $size B; $(IFS=';'; echo "${checks[*]}")"
