// A bird's flight: route, timing, mode timeline, attitude and wing pose.
// plan() precomputes once; pose() is a pure function of (Flight, time).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "motion/flight_style.h"
#include "motion/glide_plan.h"
#include "motion/rig.h"
#include "motion/route.h"
#include "motion/species.h"
#include "motion/style.h"
#include "motion/takeoff_landing.h"
#include "motion/wingbeat.h"

namespace wingbeat::motion {

enum class Model { Paper, Natural, Keyframe };
std::string_view model_name(Model model);
std::optional<Model> parse_model(std::string_view name);

// The clip: frames are numbered 1..frame_count, frame k shows time (k-1)/fps.
struct Clip {
  double fps = 24;
  int frame_count = 120;
  double time_of_frame(double frame) const { return (frame - 1) / fps; }
  double duration() const { return (frame_count - 1) / fps; }
};

// A flight's description but for the two facts pose() reads from
// PoseConstants (model, in_place): what a planned Flight keeps as `desc`.
struct FlightSetup {
  Species species;
  RouteKind route_kind = RouteKind::Bezier;
  std::vector<glm::dvec3> route_points;  // metres, world space
  RouteTables route_tables;              // coarser for a flock's simulated routes
  double speed_mps = 0;                  // natural/keyframe timing; 0 = species cruise
  double phase_offset_rad = 0;
  std::optional<double> frequency_hz;  // overrides the species' wing-beat frequency

  // Where a bird flapping in place (FlightDesc::in_place) stays and faces.
  glm::dvec3 position{0};
  double heading_rad = 0;
  std::optional<Mode> forced_mode;         // one motion for the whole clip, no mode choice
  std::optional<double> frozen_phase_rad;  // a still pose: the phase stops here
  // natural, flown on a route: the style (Auto = the species' own) and what
  // seeds its bouts besides the phase offset and the route's start, so that
  // no two birds glide in step (docs/motion-beyond.md).
  FlightStyle flight_style = FlightStyle::Auto;
  std::uint64_t style_seed = 0;
  // natural, flown on a route: start at rest on its first point and
  // accelerate to cruise; decelerate to rest on its last point with a flare
  // (src/motion/takeoff_landing.h).
  bool takeoff = false, landing = false;
};

struct FlightDesc : FlightSetup {
  Model model = Model::Natural;
  // Flapping in place (turntables, line-ups): no route is flown; the bird
  // stays at `position` facing `heading_rad`, level, unbanked.
  bool in_place = false;
};

// What the bird is doing at one instant (the per-frame record of spec §10).
struct BirdState {
  double time = 0;
  double u = 0;  // route parameter
  glm::dvec3 position{0};
  double speed = 0;                         // m/s along the route
  double heading = 0, climb = 0, bank = 0;  // radians; bank > 0 = right wing down
  Mode mode = Mode::Level;
  std::optional<Mode> from_mode;  // set while a blend runs
  double alpha = 0;
  double phase = 0;      // radians in [0, 2π)
  WingAngles left_wing;  // decomposed, before the stroke offset (spec §10)
  double amplitude = 1;  // the factor on the flap angles of eqs. 4.1–4.3 (record column)
  Style style = Style::Flap;
  // The tail's joint relative to the body: pitch (> 0 = trailing edge up)
  // and fan (the spread of its outer feathers from the closed tail).
  double tail_pitch = 0, tail_spread = 0;
  bool limited = false;  // the route asked for more than the species can (clamped)
};

struct Pose {
  BirdState state;
  std::array<RigidTransform, kPartCount> part_to_world;  // forward kinematics done
  glm::dvec3 tip_left{0}, tip_right{0};
};

// One change of the chosen motion: from `start` the bird blends towards
// `target`, starting from the pose shown then — the previous event's blend
// frozen at `source_alpha` (1 when that blend had finished).
struct ModeEvent {
  double start = 0;  // seconds (natural) or frame index from 0 (paper)
  Mode target = Mode::Level;
  double source_alpha = 1;
  double rate = 0;  // blend_rate(flight, target): α per unit of the timeline
};

// What pose() reads of a Flight besides its tables, copied there by plan()
// into a few adjacent cache lines: a flock's poses visit many flights in
// turn, and each line they touch is a likely cache (and TLB) miss.
struct PoseConstants {
  // The rig's pivots (spec §2) in the parent's frame, and the wing lengths
  // along ±X: the wrist's x in Arm1's frame, Arm2's reach to the tip.
  glm::dvec3 head{0}, tail{0}, left_shoulder{0}, right_shoulder{0};
  double left_wrist_x = 0, right_wrist_x = 0, arm2_length = 0;
  // The stroke offset, a rotation about Z: (w, 0, 0, z).
  double stroke_w = 1, stroke_z = 0;
  // Phase (spec §3): φ = phase_rate·τ + phase_base, phase_rate = 2π·frequency
  // (0 for a frozen phase; natural: times the power's frequency factor in
  // level flight), phase_base = the frozen phase + the offset. Where the
  // frequency varies, Flight::phase_table holds φ instead (phase.h).
  double phase_rate = 0, phase_base = 0;
  // The blend timeline's position = timeline_scale·τ (frames for paper), and
  // what a blend's elapsed time adds (paper: the first frame shows one step).
  double timeline_scale = 1, timeline_lead = 0;
  double speed_mps = 0;
  // The factor on the flap angles of eqs. 4.1–4.3 (natural: the species'
  // Strouhal correction, else 1); sweep angles stay as printed.
  double amplitude = 1;
  Model model = Model::Natural;
  bool in_place = false;
};

struct Flight {
  Flight() = default;
  // A flight on `route` (plan(); Route::Unset for one about to be planned).
  explicit Flight(Route r) : route(std::move(r)) {}

  PoseConstants hot;              // first: with the members below, pose()'s lines
  std::vector<ModeEvent> events;  // events[0] is the initial mode at start 0
  // natural: smoothed coordinated-turn bank sampled every bank_step seconds
  // from bank_t0 on.
  std::vector<double> bank_table;
  double bank_t0 = 0, bank_step = 1;
  // natural: the times (from, to) where the turn needs more bank than the
  // species has, flown clamped (the record's `limited`).
  std::vector<std::pair<double, double>> limited_spans;
  // natural: the same for a climb steeper than the species' max_climb (the
  // body takes that climb there; docs/motion-beyond.md, "Limits").
  std::vector<std::pair<double, double>> climb_spans;
  // natural, beats following the power required (power.h): the amplitude
  // factor on the bank table's steps; empty otherwise.
  std::vector<double> power_table;
  // natural, where the beats follow the power required and its frequency
  // varies: the running phase φ(τ) = phase_base + ∫ 2π·f(τ) dτ (radians,
  // unreduced) every phase_step seconds from phase_t0 on, read by
  // running_phase() (phase.h); empty where φ = phase_rate·τ + phase_base.
  std::vector<double> phase_table;
  double phase_t0 = 0, phase_step = 1;
  // natural flap-glide: the switches between flapping and the glide pose
  // (empty otherwise), and that pose's inner-wing flap before the stroke
  // offset: a slight dihedral of kGlideDihedral in all.
  std::vector<GlideEvent> glides;
  double glide_arm1_flap = 0;
  // What a hold is (Glide, Bound: the wings folded, Soar) and, for bounding,
  // the body's ballistic arcs about the route (docs/motion-beyond.md).
  Style hold_style = Style::Glide;
  std::vector<ArcPiece> arcs;
  // natural take-off and landing: the varying speed (inactive otherwise).
  Ends ends;
  // A straight stand-in for a default Flight: one arc sample and one
  // inverse cell hold a straight line exactly (plan() and plan_flights
  // build none).
  Route route =
      Route::from_control_points({{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {0, 0, 3}}, RouteTables{1, 1});
  FlightSetup desc;  // the model and in-place flag are stored once, in hot
  Clip clip;

  Model model() const { return hot.model; }
  bool in_place() const { return hot.in_place; }
};

// Whether `time` lies in one of the flight's limited_spans.
inline bool limited_at(const Flight& f, double time) {
  for (const auto& [from, to] : f.limited_spans)
    if (time >= from && time <= to) return true;
  return false;
}

// The glide pose's dihedral (docs/motion-beyond.md): the inner wing this
// far above the horizontal, hand in line, sweeps those of eqs. 4.4–4.5.
inline constexpr double kGlideDihedral = 0.08726646259971647;  // 5°

// The bounding sparrow's folded wing (docs/motion-beyond.md): the inner wing
// swept back along the flank and a little down, the hand in line with it;
// the stroke offset still applies (about the body's long axis it barely
// lifts a swept-back wing).
inline constexpr double kFoldArm1Flap = -0.17453292519943295;  // −10°
inline constexpr double kFoldArm1Sweep = -1.3962634015954636;  // −80°
inline constexpr double kFoldArm2Flap = 0;
inline constexpr double kFoldArm2Sweep = 0.08726646259971647;  // +5°

// The style a flight flies: the species' own for Auto, flap for the paper
// and keyframe models and for birds in place or with a forced mode.
FlightStyle effective_flight_style(const FlightDesc& desc);

Flight plan(const FlightDesc& desc, const Clip& clip);
Pose pose(const Flight& flight, double time);

}  // namespace wingbeat::motion
