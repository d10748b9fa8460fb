#!/usr/bin/env bash
# The farm's numbers (docs/farm.md): the same 24 frames rendered locally on
# every core and on this machine's own one-node Slurm (tools/slurm/cluster.sh)
# as 2 tasks x 1 CPU, each twice, alternating, in one run; and the cost of
# `wingbeat check` on 1000 frames. Prints wall times and their ratio.
#   tools/slurm/bench.sh [BUILD_DIR] [SCRATCH]     (as root; default build, /tmp/wingbeat-farm-bench)
set -uo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
bin=$(realpath "${1:-$src/build}/wingbeat")
scratch=$(realpath -m "${2:-/tmp/wingbeat-farm-bench}")
source "$src/tests/cli/lib/setup.sh"
fresh_scratch "$scratch"
start_cluster "$scratch/cluster" 2 || exit 1

scene=$src/scenes/fig5_2_natural.toml
flags=(--frames 1-24 --resolution 640x360 --spp 16)
isa=$("$bin" farm "$scene" --out "$scratch/plan/f.####.png" --tasks 2 "${flags[@]}" >/dev/null 2>&1 &&
  grep -o -- '--isa [a-z0-9.]*' "$scratch/plan/"*.sbatch | head -1 | cut -d' ' -f2)
now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }

local_runs=() farm_runs=()
for run in 1 2; do
  t0=$(now)
  "$bin" render "$scene" --out "$scratch/local$run/f.####.png" "${flags[@]}" --isa "$isa" --threads 2 --quiet || exit 1
  t1=$(now)
  "$bin" farm "$scene" --out "$scratch/farm$run/f.####.png" --tasks 2 --cpus-per-task 1 "${flags[@]}" \
    --submit --wait >/dev/null 2>"$scratch/farm$run.err" || { cat "$scratch/farm$run.err"; exit 1; }
  t2=$(now)
  local_runs+=("$(secs "$t0" "$t1")")
  farm_runs+=("$(secs "$t1" "$t2")")
  for f in "$scratch/local$run"/f.*.png; do
    cmp -s "$f" "$scratch/farm$run/$(basename "$f")" || echo "DIFFERS: $(basename "$f")"
  done
done
echo "24 frames of $(basename "$scene") at 640x360, 16 spp:"
for run in 1 2; do
  l=${local_runs[run - 1]} f=${farm_runs[run - 1]}
  echo "  run $run: local (2 threads) $l s, farm (2 tasks x 1 CPU, submit to all checked) $f s, farm/local $(awk -v a="$f" -v b="$l" 'BEGIN { printf "%.3f", a / b }')"
done

# check on 1000 frames: 1000 small frames rendered once, then checked.
write_clip_scene "$scratch/k.toml" 1000 "160, 90" 1 "" "15, 6, -25" "15, 6, 0"
"$bin" render "$scratch/k.toml" --out "$scratch/k/f.####.png" --quiet || exit 1
t0=$(now)
"$bin" check "$scratch/k/f.####.png" --scene "$scratch/k.toml" --quiet
t1=$(now)
echo "check, 1000 frames of 160x90 PNG: $(secs "$t0" "$t1") s"
# 1000 frames at 1080p: one frame copied 999 times (check decodes every pixel
# whatever the frame number says, so the cost is the same; exit 1 is expected).
"$bin" render "$scratch/k.toml" --out "$scratch/hd/f.####.png" --frames 1 --resolution 1920x1080 --quiet || exit 1
for n in $(seq 2 1000); do cp "$scratch/hd/f.0001.png" "$scratch/hd/$(printf 'f.%04d.png' "$n")"; done
t0=$(now)
"$bin" check "$scratch/hd/f.####.png" --scene "$scratch/k.toml" --resolution 1920x1080 --quiet
t1=$(now)
echo "check, 1000 frames of 1920x1080 PNG: $(secs "$t0" "$t1") s"
