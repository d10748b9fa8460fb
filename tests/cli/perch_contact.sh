#!/usr/bin/env bash
# scenes/takeoff_landing.toml's pigeon at rest on its perches (issue 14): at
# the first frame, before take-off, no vertex of the bird is below the
# ground; at the last frame, landed, none is inside the post (shaft and cap,
# tools/props/make_tower.py --post) and the body stands on the cap, no higher
# above it than a pigeon's legs. The vertices are the renderer's own
# (`export --vertices`), so the nose-up body and the lowered, fanned tail are
# where the frames draw them.
# Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@"
cd "$scratch" || exit 1
scene=$src/scenes/takeoff_landing.toml
last=$("$bin" motion "$scene" 2>/dev/null | tail -n 1 | cut -d, -f1)
[[ $last =~ ^[0-9]+$ ]] || { fail "no last frame from wingbeat motion"; finish perch_contact; exit; }
"$bin" export "$scene" --frames "1,$last" --vertices verts.csv 2>/dev/null ||
  fail "export --vertices failed"
contact=$(python3 - verts.csv <<'PY'
import csv, math, sys

# The post of scenes/takeoff_landing.toml: at x = 6, z = -2, a 0.1 m shaft
# to 1.5 m, then a 0.14 m cap 3 cm thick (make_tower.py --post).
POST_X, POST_Z, SHAFT_R, SHAFT_TOP, CAP_R, CAP_TOP = 6.0, -2.0, 0.1, 1.5, 0.14, 1.53
LEGS = 0.08  # a pigeon's tarsus and toes, most the body may stand above the cap
rows = list(csv.DictReader(open(sys.argv[1])))
times = sorted({float(r["time_s"]) for r in rows})
first = [r for r in rows if float(r["time_s"]) == times[0]]
last = [r for r in rows if float(r["time_s"]) == times[-1]]
ground = min(float(r["y"]) for r in first)
inside = 0
for r in last:
    x, y, z = float(r["x"]), float(r["y"]), float(r["z"])
    d = math.hypot(x - POST_X, z - POST_Z)
    if (d < SHAFT_R and y < SHAFT_TOP) or (d < CAP_R and y < CAP_TOP):
        inside += 1
body = min(float(r["y"]) for r in last if r["part"] == "Body") - CAP_TOP
print(f"take-off: lowest vertex {ground:.4f} m above the ground ({len(first)} vertices)")
print(f"landed: {inside} of {len(last)} vertices inside the post; body {body:.4f} m above the cap")
ok = ground >= 0 and inside == 0 and 0 <= body <= LEGS
sys.exit(0 if ok else 1)
PY
) || fail "the pigeon passes into its perch"
echo "$contact"
finish perch_contact "$(echo "$contact" | tr '\n' ';')"
