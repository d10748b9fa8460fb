#!/usr/bin/env bash
# What each compositing pass costs (docs/compositing.md): the EXR's size and
# the render's CPU time for frame 50 of scenes/fig5_2_natural.toml at 480x270,
# 16 spp, one thread, each pass set with the beauty. The sets take turns, five
# rounds, and each reports its median CPU time (user + sys), so that other
# work on the machine weighs on all of them alike; ratios are to the beauty.
# Usage: tools/measure-passes.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$src/build}/wingbeat
out=${2:-$src/out/passes}
mkdir -p "$out"
sets=('beauty' 'beauty depth' 'beauty normal' 'beauty id' 'beauty depth normal id'
      'beauty cryptomatte' 'beauty vector' 'beauty depth normal id cryptomatte vector')
for i in "${!sets[@]}"; do
  list=$(printf '"%s", ' ${sets[$i]})
  sed "/^\[render\]/a passes = [${list%, }]" "$src/scenes/fig5_2_natural.toml" >"$out/set$i.toml"
done
for round in 1 2 3 4 5; do
  for i in "${!sets[@]}"; do
    /usr/bin/time -f '%U %S' -o "$out/time" "$bin" render "$out/set$i.toml" \
      --out "$out/set$i.####.exr" --frames 50 --resolution 480x270 --spp 16 --threads 1 --quiet
    awk '{print $1 + $2}' "$out/time" >>"$out/set$i.cpu"
  done
done
base=$(sort -g "$out/set0.cpu" | sed -n 3p)
printf '| passes | EXR bytes | CPU s (median of 5) | × beauty |\n|---|---|---|---|\n'
for i in "${!sets[@]}"; do
  med=$(sort -g "$out/set$i.cpu" | sed -n 3p)
  printf '| %s | %d | %.2f | %.2f |\n' "${sets[$i]}" "$(stat -c %s "$out/set$i.0050.exr")" "$med" \
    "$(echo "$med / $base" | bc -l)"
done
