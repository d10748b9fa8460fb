#!/usr/bin/env bash
# Noise at equal time, wingbeat against Blender's Cycles (issue 16;
# docs/performance.md, "Versus Cycles"): the same posed frame as
# tools/bench-vs-cycles.sh (the default clip's frame 33, shutter closed,
# direct light only), Cycles at --spp sets the time; wingbeat gets the most
# samples that fit that time. Each image is compared with a converged render
# of itself (--ref-spp, or 4 times the image's spp if more; another seed), in linear float EXR: relative RMS error
# = RMS(image - reference) / mean(reference) over R, G, B. Whatever [render]
# keys the scene has (filter, adaptive sampling...) apply to wingbeat's renders.
#
#   tools/quality-vs-cycles.sh [--scene FILE] [--frame N] [--resolution WxH]
#                              [--spp N] [--ref-spp N] [--threads N] [--json FILE]
set -euo pipefail
source "$(dirname "$0")/cycles/lib.sh"

scene=$repo/scenes/fig5_2_natural.toml frame=33 resolution=480x270 spp=16 ref_spp=1024 threads=2
json=$repo/out/quality_vs_cycles.json
read_options "scene frame resolution spp ref-spp threads json" "$@"
command -v oiiotool >/dev/null || die "oiiotool is not installed (openimageio-tools)"

work=$(mktemp -d "${TMPDIR:-/tmp}/quality-vs-cycles.XXXXXX")
trap 'rm -rf "$work"' EXIT

scene_with "$scene" "$work/closed.toml" render shutter 0 draw_route false
"$bin" export "$scene" -o "$work/frame.glb" --no-route || die "wingbeat export failed"

# rel_rms IMAGE REFERENCE: RMS of the difference over R, G, B / their mean in the reference.
rel_rms() {
  local rms mean
  rms=$(oiiotool "$2" --ch R,G,B "$1" --ch R,G,B --diff 2>&1 | sed -n 's/^ *RMS error = //p')
  mean=$(oiiotool "$2" --ch R,G,B --printstats 2>&1 | sed -n 's/^ *Stats Avg: //p' | sed 's/ (.*//')
  [[ -n $rms && -n $mean ]] || die "oiiotool gave no RMS or mean for $1 against $2"
  python3 -c "import sys; m = [float(v) for v in sys.argv[2].split()]; print(float(sys.argv[1]) / (sum(m) / len(m)))" "$rms" "$mean"
}

# wingbeat's render into an EXR; prints its seconds (the progress log's).
wb_exr() {  # wb_exr SPP SEED OUT.exr
  local s
  s=$("$bin" render "$work/closed.toml" --frames "$frame" --resolution "${w}x$h" --spp "$1" \
    --seed "$2" --threads "$threads" --out "$work/wb.####.exr" 2>&1 >/dev/null |
    sed -n -E 's/^frame [0-9]+ \([0-9]+\/[0-9]+\) .* ([0-9.]+) s [0-9.]+ Mrays\/s$/\1/p')
  [[ -n $s ]] || die "wingbeat render at $1 spp printed no frame time"
  mv "$(printf '%s/wb.%04d.exr' "$work" "$frame")" "$3"
  echo "$s"
}

common=(--glb "$work/frame.glb" --scene "$scene" --frame "$frame" --width "$w" --height "$h"
  --shutter 0)
echo "Cycles at $spp spp, then its $ref_spp-spp reference..." >&2
# The faster of two renders sets the time (the first also loads Cycles' kernels).
cy=$(cycles_run "$work/cycles.log" "${common[@]}" --spp "$spp" --repeat 2 --out "$work/cycles.exr")
cy_s=$(python3 -c "import json,sys; print(json.loads(sys.argv[1])['seconds'])" "$cy")
cycles_run "$work/cycles_ref.log" "${common[@]}" --spp "$ref_spp" --seed 1 \
  --out "$work/cycles_ref.exr" >/dev/null

echo "wingbeat: the most samples within Cycles' $cy_s s, then its $ref_spp-spp reference..." >&2
probe=$(wb_exr "$spp" 0 "$work/wb_probe.exr")
wb_spp=$(python3 -c "import sys; print(max(1, int($spp * float(sys.argv[1]) / max(float(sys.argv[2]), 0.005))))" "$cy_s" "$probe")
for _ in 1 2 3; do  # down while over the time (the estimate assumes time ~ spp)
  wb_s=$(wb_exr "$wb_spp" 0 "$work/wb.exr")
  python3 -c "import sys; sys.exit(float(sys.argv[1]) > float(sys.argv[2]))" "$wb_s" "$cy_s" && break
  wb_spp=$(python3 -c "import sys; print(max(1, int($wb_spp * float(sys.argv[2]) / float(sys.argv[1]) * 0.95)))" "$wb_s" "$cy_s")
done
# Converged means well past the image's own samples: at least 4 times them.
wb_ref_spp=$((ref_spp > 4 * wb_spp ? ref_spp : 4 * wb_spp))
wb_exr "$wb_ref_spp" 1 "$work/wb_ref.exr" >/dev/null

wb_err=$(rel_rms "$work/wb.exr" "$work/wb_ref.exr")
cy_err=$(rel_rms "$work/cycles.exr" "$work/cycles_ref.exr")

mkdir -p "$(dirname "$json")"
CYCLES_DIR=$cycles_dir python3 - "$json" "$scene" "$frame" "$w" "$h" "$threads" "$ref_spp" "$cy" "$wb_spp" "$wb_s" \
  "$wb_err" "$cy_err" "$wb_ref_spp" <<'EOF'
import json, os, sys
sys.dont_write_bytecode = True  # nothing written into tools/cycles
sys.path.insert(0, os.environ["CYCLES_DIR"])
from results import write_results
path, scene, frame, w, h, threads, ref_spp, cy, wb_spp, wb_s, wb_err, cy_err, wb_ref = sys.argv[1:]
cy = json.loads(cy)
r = {
    "scene": scene, "frame": int(frame), "resolution": [int(w), int(h)], "threads": int(threads),
    "reference_spp": int(ref_spp), "blender": cy["blender"],
    "cycles": {"spp": cy["spp"], "seconds": cy["seconds"], "relative_rms": float(cy_err),
               "reference_spp": int(ref_spp)},
    "wingbeat": {"spp": int(wb_spp), "seconds": float(wb_s), "relative_rms": float(wb_err),
                 "reference_spp": int(wb_ref)},
    "load_average": os.getloadavg()[0],
}
r["error_ratio"] = r["wingbeat"]["relative_rms"] / r["cycles"]["relative_rms"]
write_results(path, r, ("cycles", "wingbeat"))
c, b = r["cycles"], r["wingbeat"]
print(f"frame {frame} of {scene} at {w}x{h}, {threads} threads, "
      f"references at {ref_spp} (Cycles) and {wb_ref} (wingbeat) spp")
print(f"Cycles   {c['spp']:5d} spp in {c['seconds']:.3f} s: relative RMS error {c['relative_rms']:.5f}")
print(f"wingbeat {b['spp']:5d} spp in {b['seconds']:.3f} s: relative RMS error {b['relative_rms']:.5f}")
print(f"wingbeat's error / Cycles' = {r['error_ratio']:.3f} (target <= 0.25); wrote {path}")
EOF
