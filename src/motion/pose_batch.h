// Many poses at once (issue 15): a PoseBatch is built once for a set of
// flights, then lane i is one of them at one time, so a flock's birds at
// one frame and one bird's shutter steps are both a batch.
// The common lanes — natural flapping, blends and holds (glide, bound,
// soar) on a route — are posed in SIMD lanes (Highway, dispatched to the
// CPU's widest of AVX-512, AVX2 and SSE4 at run time, one lane on plain
// x86-64); the rest (paper, keyframe, in place, take-off and landing, a
// climb past the species' limit, a vertical stretch, a blend from a blend
// from a blend)
// by pose() itself. Every lane equals pose() of its flight at its time
// (tests/pose_batch_test.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "motion/flight.h"
#include "motion/timing.h"

namespace wingbeat::motion {

// What a batch's lane reads of its flight besides the route, copied once
// when the batch is built (issue 15): a flock's frame visits a thousand
// flights, and a Flight's members lie on some twenty cache lines in a dozen
// heap blocks. With these records side by side, a frame reads each flight's
// record in order and, of the flight itself, only its route and the places
// in its time tables that the time asks for (their lines prefetched a few
// lanes ahead, from the record alone).
struct alignas(64) BatchFlight {
  const Flight* flight = nullptr;
  bool scalar = true;  // a rare path: paper, keyframe, in place, take-off or landing
  bool bound = false;  // the held pose is the folded wing (else the glide's)
  Style hold_style = Style::Glide;
  double speed = 0, length = 0, derivative_scale = 0;  // route: m/s, metres, 3n
  double amplitude = 1;  // the species' Strouhal factor (PoseConstants::amplitude)
  double max_climb = 0;  // the climb past which the lane goes to pose() (∞: no climb limit)
  double slowness = 0;   // 1 − speed/cruise, ≥ 0 (head and tail)
  double glide_arm1_flap = 0;
  // The time tables (phase.h's sampled_at and table_phase) and the blend
  // timeline (mode_choice.h's event_at).
  std::span<const double> bank, power, phase;
  double bank_t0 = 0, bank_step = 1, phase_t0 = 0, phase_step = 1;
  double phase_rate = 0, phase_base = 0, timeline_scale = 1, timeline_lead = 0;
  std::span<const ModeEvent> events;
  std::span<const GlideEvent> glides;
  std::span<const ArcPiece> arcs;
  std::span<const std::pair<double, double>> limited_spans;
  // The rig (PoseConstants).
  glm::dvec3 head{0}, tail{0}, left_shoulder{0}, right_shoulder{0};
  double left_wrist_x = 0, right_wrist_x = 0, arm2_length = 0, stroke_w = 1, stroke_z = 0;
};
BatchFlight batch_flight(const Flight& flight);

// Many flights posed together: built once per set of flights (they must
// outlive it and stay unchanged), then asked for any lanes at any times.
class PoseBatch {
 public:
  PoseBatch() = default;
  explicit PoseBatch(std::span<const Flight> flights);
  explicit PoseBatch(std::span<const Flight* const> flights);
  std::size_t size() const { return flights_.size(); }

  // out[i] = pose(flight i, time) for every flight of the batch.
  void pose_all(double time, std::span<Pose> out) const;
  // out[i] = pose(flight which[i], times[i]); the three spans have the same length.
  void pose(std::span<const std::uint32_t> which, std::span<const double> times,
            std::span<Pose> out) const;
  // Whether flight i at `time` is posed in SIMD lanes (else by pose()).
  bool in_lanes(std::size_t i, double time) const;

 private:
  std::vector<BatchFlight> flights_;
};

// out[i] = pose(*flights[i], times[i]) within 1e-9 (bit for bit on the
// machines measured); the three spans have the same length. A PoseBatch
// built for the call: one built once and kept is faster.
void pose_batch(std::span<const Flight* const> flights, std::span<const double> times,
                std::span<Pose> out);

// The SIMD target pose_batch runs on this CPU ("AVX3" = AVX-512, "AVX2", ...).
const char* pose_batch_target();

}  // namespace wingbeat::motion
