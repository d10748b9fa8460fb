#!/usr/bin/env bash
# wingbeat against Blender's Cycles on the same posed frame (issue 15;
# docs/performance.md, "Versus Cycles"): the default clip's frame 33,
# exported with `wingbeat export`, rendered by both with the same camera,
# resolution, spp, sun, sky and checker ground, direct light only, box
# filter, 2 threads; shutter closed, then motion blur on in both. Prints
# seconds per frame, their ratio and the bird silhouette IoU; writes JSON.
#
#   tools/bench-vs-cycles.sh [--scene FILE] [--frame N] [--resolution WxH]
#                            [--spp N] [--threads N] [--repeat N] [--json FILE]
set -euo pipefail
source "$(dirname "$0")/cycles/lib.sh"

scene=$repo/scenes/fig5_2_natural.toml frame=33 resolution=960x540 spp=16 threads=2 repeat=2
json=$repo/out/bench_vs_cycles.json
read_options "scene frame resolution spp threads repeat json" "$@"

work=$(mktemp -d "${TMPDIR:-/tmp}/bench-vs-cycles.XXXXXX")
trap 'rm -rf "$work"' EXIT

# The scene's own shutter for the motion-blurred pair (wingbeat's default 0.5).
shutter=$(python3 -c "import tomllib,sys; print(tomllib.load(open(sys.argv[1],'rb')).get('render',{}).get('shutter',0.5))" "$scene")
# The route is a line in the export, which Cycles does not render: off in both.
scene_with "$scene" "$work/closed.toml" render shutter 0 draw_route false
scene_with "$scene" "$work/blur.toml" render shutter "$shutter" draw_route false
scene_with "$work/closed.toml" "$work/m1.toml" sky kind '"none"'
scene_with "$work/m1.toml" "$work/mask.toml" ground kind '"none"'  # the birds alone: alpha

# Keys 8 times a frame, so that the motion blur of both follows the wings.
"$bin" export "$scene" -o "$work/frame.glb" --samples-per-frame 8 --no-route ||
  die "wingbeat export failed"

echo "wingbeat, shutter closed..." >&2
read -r wb_closed wb_closed_cpu < <(wingbeat_seconds "$work/closed.toml" "$frame" "$w" "$h" "$spp" "$threads" "$repeat" "$work/wb.png")
read -r wb_blur wb_blur_cpu < <(wingbeat_seconds "$work/blur.toml" "$frame" "$w" "$h" "$spp" "$threads" "$repeat" "$work/wb_blur.png")
[[ -n $wb_closed && -n $wb_blur ]] || die "no wingbeat times"
"$bin" render "$work/mask.toml" --frames "$frame" --resolution "${w}x$h" --spp 16 --quiet \
  --out "$work/wb_mask.####.png" || die "wingbeat mask render failed"
wb_mask=$(printf '%s/wb_mask.%04d.png' "$work" "$frame")

echo "Cycles, shutter closed, then motion blur..." >&2
common=(--glb "$work/frame.glb" --scene "$scene" --frame "$frame" --width "$w" --height "$h"
  --spp "$spp" --repeat "$repeat")
cy_closed=$(cycles_run "$work/cycles.log" "${common[@]}" --shutter 0 --out "$work/cycles.png" \
  --mask "$work/cycles_mask.png" --mask-of "$wb_mask")
cy_blur=$(cycles_run "$work/cycles_blur.log" "${common[@]}" --shutter "$shutter")

mkdir -p "$(dirname "$json")"
CYCLES_DIR=$cycles_dir python3 - "$json" "$scene" "$frame" "$w" "$h" "$spp" "$threads" "$shutter" \
  "$wb_closed" "$wb_blur" "$cy_closed" "$cy_blur" "$wb_closed_cpu" "$wb_blur_cpu" <<'EOF'
import json, os, sys
sys.dont_write_bytecode = True  # nothing written into tools/cycles
sys.path.insert(0, os.environ["CYCLES_DIR"])
from results import write_results
(path, scene, frame, w, h, spp, threads, shutter, wb_c, wb_b, cy_c, cy_b, wb_c_cpu,
 wb_b_cpu) = sys.argv[1:]
cy_c, cy_b = json.loads(cy_c), json.loads(cy_b)
wb_c, wb_b, wb_c_cpu, wb_b_cpu = float(wb_c), float(wb_b), float(wb_c_cpu), float(wb_b_cpu)
def pair(wb, wb_cpu, cy):
    # cpu: Cycles' render call against wingbeat's whole process (an upper
    # bound for it), steadier than wall seconds on a shared machine.
    return {"wingbeat_s": wb, "cycles_s": cy["seconds"], "ratio": cy["seconds"] / wb,
            "wingbeat_process_cpu_s": wb_cpu, "cycles_cpu_s": cy["cpu_seconds"],
            "cpu_ratio": cy["cpu_seconds"] / wb_cpu}
r = {
    "scene": scene, "frame": int(frame), "resolution": [int(w), int(h)], "spp": int(spp),
    "threads": int(threads), "blender": cy_c["blender"],
    "shutter_closed": pair(wb_c, wb_c_cpu, cy_c),
    "motion_blur": dict(shutter=float(shutter), **pair(wb_b, wb_b_cpu, cy_b)),
    "silhouette_iou": cy_c["iou"],
    "silhouette_pixels": {"cycles": cy_c["mask_pixels"][0], "wingbeat": cy_c["mask_pixels"][1]},
    "load_average": os.getloadavg()[0],
}
write_results(path, r, ("shutter_closed", "motion_blur"))
c, b = r["shutter_closed"], r["motion_blur"]
print(f"frame {frame} of {scene} at {w}x{h}, {spp} spp, {threads} threads, Blender {r['blender']}")
print(f"shutter closed: wingbeat {c['wingbeat_s']:.3f} s, Cycles {c['cycles_s']:.3f} s: "
      f"{c['ratio']:.1f}x (target >= 10x); CPU {c['cpu_ratio']:.1f}x")
print(f"motion blur {shutter}: wingbeat {b['wingbeat_s']:.3f} s, Cycles {b['cycles_s']:.3f} s: "
      f"{b['ratio']:.1f}x; CPU {b['cpu_ratio']:.1f}x")
print(f"bird silhouette IoU {r['silhouette_iou']:.4f} (>= 0.95: the same frame); wrote {path}")
EOF
