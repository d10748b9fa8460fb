#!/usr/bin/env bash
# tools/bench-vs-cycles.sh and tools/quality-vs-cycles.sh run end to end with
# Blender's Cycles at a tiny size: their JSON holds finite positive seconds,
# ratios and errors, and the bird's silhouette in Cycles and in wingbeat
# agree (IoU >= 0.95: both rendered the same posed frame). No time is
# asserted. Label real_tool: never skipped. Arguments: binary, source dir, scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@"
need_tool blender oiiotool

WINGBEAT=$bin "$src/tools/bench-vs-cycles.sh" --resolution 240x135 --spp 4 --repeat 1 \
  --json "$scratch/bench.json" >"$scratch/bench.log" 2>&1 || fail "bench-vs-cycles: $(tail -n 5 "$scratch/bench.log")"
WINGBEAT=$bin "$src/tools/quality-vs-cycles.sh" --resolution 120x68 --spp 2 --ref-spp 32 \
  --json "$scratch/quality.json" >"$scratch/quality.log" 2>&1 || fail "quality-vs-cycles: $(tail -n 5 "$scratch/quality.log")"
cat "$scratch/bench.log" "$scratch/quality.log"

python3 - "$scratch/bench.json" "$scratch/quality.json" <<'PY' || fail "the JSON does not hold what it should"
import json, math, sys
b, q = (json.load(open(p)) for p in sys.argv[1:])
def positive(where, v):
    if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
        sys.exit(f"{where} = {v!r}: not a finite positive number")
for part in ("shutter_closed", "motion_blur"):
    for k in ("wingbeat_s", "cycles_s", "ratio"):
        positive(f"bench.{part}.{k}", b[part][k])
positive("bench.silhouette_iou", b["silhouette_iou"])
if b["silhouette_iou"] < 0.95:
    sys.exit(f"bird silhouettes differ: IoU {b['silhouette_iou']:.4f} < 0.95")
for part in ("cycles", "wingbeat"):
    for k in ("spp", "seconds", "relative_rms"):
        positive(f"quality.{part}.{k}", q[part][k])
positive("quality.error_ratio", q["error_ratio"])
print(f"IoU {b['silhouette_iou']:.4f}")
PY
finish vs_cycles "IoU $(python3 -c "import json,sys; print(round(json.load(open(sys.argv[1]))['silhouette_iou'], 4))" "$scratch/bench.json")"
