// Many poses at once (issue 15): lane i is flights[i] at times[i], so a
// flock's birds at one frame and one bird's shutter steps are both a batch.
// The common lanes — natural flapping, blends and holds (glide, bound,
// soar) on a route — are posed in SIMD lanes (Highway, dispatched to the
// CPU's widest of AVX-512, AVX2 and SSE4 at run time, one lane on plain
// x86-64); the rest
// (paper, keyframe, in place, take-off and landing, a climb past the
// species' limit, a vertical stretch, a blend from a blend) by pose() itself.
// Every lane equals pose(flights[i], times[i]) (tests/pose_batch_test.cpp).
#pragma once

#include <cstddef>
#include <span>

#include "motion/flight.h"
#include "motion/timing.h"

namespace wingbeat::motion {

// One lane's inputs before the trigonometry, each taken by the helper that
// pose() itself calls (flight.cpp), so that a change there reaches both.
// A lane whose route direction turns out vertical or degenerate, or whose
// climb is past the species' limit, is still pose()'s.
struct PoseInputs {
  bool scalar = true;  // a rare path: the lane is posed by pose() instead
  // The route sample's u and speed; its position and direction are the SIMD
  // lanes', from the segment's control points at its local t, the distance
  // flown and a bound's arc offset.
  RouteSample route;
  const glm::dvec3* segment = nullptr;
  double segment_t = 0, distance = 0, arc = 0;
  bool has_arc = false;
  double bank = 0;
  double phi = 0;                                   // the wing phase in [0, 2π)
  Mode target = Mode::Level, source = Mode::Level;  // source: the blend's from-mode
  bool blending = false;
  double alpha = 1;
  double amplitude = 1;
  double hold = 0;     // the held pose's weight (glide_weight)
  bool bound = false;  // the held pose is the folded wing (else the glide's)
  double glide_arm1_flap = 0;
  Style style = Style::Flap;
  bool limited = false;  // limited_at (a steep climb sends the lane to pose())
  double max_climb = 0;  // the climb past which the lane goes to pose() (∞: no climb limit)
  double slowness = 0;   // 1 − speed/cruise, ≥ 0 (head and tail)
};
PoseInputs pose_inputs(const Flight& flight, double time);

// out[i] = pose(*flights[i], times[i]) within 1e-9 (bit for bit on the
// machines measured); the three spans have the same length.
void pose_batch(std::span<const Flight* const> flights, std::span<const double> times,
                std::span<Pose> out);

// The SIMD target pose_batch runs on this CPU ("AVX3" = AVX-512, "AVX2", ...).
const char* pose_batch_target();

}  // namespace wingbeat::motion
