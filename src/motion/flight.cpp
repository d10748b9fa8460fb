#include "motion/flight.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "motion/attitude.h"
#include "motion/mode_choice.h"
#include "motion/timing.h"

namespace wingbeat::motion {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr double kBankSmoothing = 0.25;  // s, half-width of the natural bank's moving average
constexpr int kMaxBlendDepth = 16;

struct ArmJoints {
  glm::dquat arm1, arm2;  // left wing
};

ArmJoints joints_of(const WingAngles& a) {
  return {joint_rotation(a.arm1_flap, a.arm1_sweep, true),
          joint_rotation(a.arm2_flap, a.arm2_sweep, true)};
}

ArmJoints pure_joints(Mode mode, double phi) {
  return joints_of(wing_angles(mode, phi));
}

// The pose of event e at blend weight alpha, recursively blending from the
// pose that was shown when e began (spec §7: no jump on a change of target).
// `target` is pure_joints(f.events[e].target, phi).
ArmJoints blended_joints(const Flight& f, int e, double alpha, double phi, const ArmJoints& target,
                         int depth = 0) {
  if (e == 0 || alpha >= 1) return target;
  const double src_alpha = f.events[e].source_alpha;
  const ArmJoints source =
      (e - 1 == 0 || src_alpha >= 1 || depth >= kMaxBlendDepth)
          ? pure_joints(f.events[e - 1].target, phi)
          : blended_joints(f, e - 1, src_alpha, phi, pure_joints(f.events[e - 1].target, phi),
                           depth + 1);
  return {nlerp(source.arm1, target.arm1, alpha), nlerp(source.arm2, target.arm2, alpha)};
}

glm::dvec3 heading_step(double heading, double metres) {
  return metres / 3.0 * glm::dvec3(std::sin(heading), 0, std::cos(heading));
}

// Mirror of a left-wing joint rotation for the right wing (reflection x → −x).
glm::dquat mirror(const glm::dquat& q) { return {q.w, q.x, -q.y, -q.z}; }

std::vector<double> smoothed_bank_table(const Flight& f, double t0, double t1, double step) {
  const int n = static_cast<int>(std::ceil((t1 - t0) / step)) + 1;
  std::vector<double> raw(n), out(n);
  for (int i = 0; i < n; ++i)
    raw[i] = coordinated_turn_bank(f, sample_route(f, t0 + i * step));
  // Moving average by prefix sums: removes the jitter of curvature changes at
  // segment joins without lagging the turn.
  const int w = std::max(1, static_cast<int>(kBankSmoothing / step));
  std::vector<double> prefix(n + 1, 0);
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + raw[i];
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - w), b = std::min(n - 1, i + w);
    out[i] = (prefix[b + 1] - prefix[a]) / (b - a + 1);
  }
  return out;
}

}  // namespace

std::string_view model_name(Model model) {
  switch (model) {
    case Model::Paper: return "paper";
    case Model::Natural: return "natural";
    case Model::Keyframe: return "keyframe";
  }
  return "?";
}

std::optional<Model> parse_model(std::string_view name) {
  for (Model m : {Model::Paper, Model::Natural, Model::Keyframe})
    if (model_name(m) == name) return m;
  return std::nullopt;
}

Flight plan(const FlightDesc& desc, const Clip& clip) {
  Flight f;
  f.desc = desc;
  f.clip = clip;
  // In place: a 1 m straight stand-in route along the heading keeps every
  // route query defined (straight, so no turn and no bank).
  f.route = desc.in_place
                ? Route::from_control_points(
                      {desc.position, desc.position + heading_step(desc.heading_rad, 1),
                       desc.position + heading_step(desc.heading_rad, 2),
                       desc.position + heading_step(desc.heading_rad, 3)})
                : Route::make(desc.route_kind, desc.route_points);
  f.frequency_hz = desc.frequency_hz.value_or(desc.species.wingbeat_hz);
  f.speed_mps = desc.speed_mps > 0 ? desc.speed_mps : desc.species.cruise_mps;
  f.events = choose_modes(f);
  f.stroke_offset =
      joint_rotation(desc.model == Model::Natural ? desc.species.stroke_offset_rad : 0.0, 0, true);
  if (desc.model == Model::Natural) {
    // One second either side covers any shutter interval.
    f.bank_t0 = -1.0;
    const double t1 = clip.duration() + 1.0;
    f.bank_step = std::max(1.0 / 240.0, (t1 - f.bank_t0) / 2e5);
    f.bank_table = smoothed_bank_table(f, f.bank_t0, t1, f.bank_step);
  }
  return f;
}

Pose pose(const Flight& f, double time) {
  Pose p;
  BirdState& s = p.state;
  const Species& sp = f.desc.species;
  const RouteSample r = sample_route(f, time);
  s.time = time;
  s.u = r.u;
  s.position = r.position;
  s.speed = r.speed;
  // A unit vector's components cannot overflow: no need for hypot's care.
  const double horizontal =
      std::sqrt(r.direction.x * r.direction.x + r.direction.z * r.direction.z);
  s.heading = heading_at(f.route, r.u, r.direction, horizontal);
  s.climb = climb_of(r.direction, horizontal);
  switch (f.desc.model) {
    case Model::Paper: s.bank = paper_bank(f.route, r.u); break;
    case Model::Natural: {
      const double x = std::clamp((time - f.bank_t0) / f.bank_step, 0.0,
                                  static_cast<double>(f.bank_table.size() - 1));
      const size_t i = std::min(static_cast<size_t>(x), f.bank_table.size() - 2);
      const double w = x - static_cast<double>(i);
      s.bank = f.bank_table[i] * (1 - w) + f.bank_table[i + 1] * w;
      break;
    }
    case Model::Keyframe: s.bank = 0; break;
  }

  // Phase φ = 2π f τ + offset (spec §3).
  const double running = f.desc.frozen_phase_rad ? 0.0 : kTwoPi * f.frequency_hz * time;
  // Reduced by a multiple of 2π rather than fmod (a slow exact remainder);
  // the difference is a rounding of 2π·n, 1e-14 rad after a thousand beats.
  const double phase = running + f.desc.frozen_phase_rad.value_or(0.0) + f.desc.phase_offset_rad;
  s.phase = phase - kTwoPi * std::floor(phase / kTwoPi);
  if (s.phase >= kTwoPi) s.phase -= kTwoPi;
  if (s.phase < 0) s.phase += kTwoPi;

  // The blend timeline runs in frames for paper, seconds otherwise.
  const double position = f.desc.model == Model::Paper ? time * f.clip.fps : time;
  double alpha = 1;
  const int e = event_at(f, position, alpha);
  s.mode = f.events[e].target;
  const WingAngles target = wing_angles(s.mode, s.phase);
  const ArmJoints joints = blended_joints(f, e, alpha, s.phase, joints_of(target));
  if (e > 0 && alpha < 1) {
    s.from_mode = f.events[e - 1].target;
    s.alpha = alpha;
    decompose_joint(joints.arm1, s.left_wing.arm1_flap, s.left_wing.arm1_sweep);
    decompose_joint(joints.arm2, s.left_wing.arm2_flap, s.left_wing.arm2_sweep);
  } else {
    s.left_wing = target;  // exact equation values
  }

  // Forward kinematics (spec §2): Body → Head, Tail, Arm1 → Arm2.
  const Rig& rig = sp.rig;
  const glm::dquat arm1_left = f.stroke_offset * joints.arm1;
  auto& w = p.part_to_world;
  // Where the heading is the direction's own (not borrowed from a nearby
  // point of a vertical stretch), the rotation comes from the direction.
  const glm::dquat body = horizontal > 1e-9 ? body_rotation(r.direction, horizontal, s.bank)
                                            : body_rotation(s.heading, s.climb, s.bank);
  w[index(Part::Body)] = {body, s.position};
  const RigidTransform& root = w[index(Part::Body)];
  auto child = [&](Part part, Part parent, const glm::dquat& q) {
    w[index(part)] = w[index(parent)] * RigidTransform{q, rig.pivot[index(part)]};
  };
  // Head and tail are fixed to the body: its rotation, at their pivots (the
  // product with an identity rotation would only cost time).
  for (Part part : {Part::Head, Part::Tail})
    w[index(part)] = {root.rotation, root.rotation * rig.pivot[index(part)] + root.translation};
  child(Part::LeftArm1, Part::Body, arm1_left);
  child(Part::LeftArm2, Part::LeftArm1, joints.arm2);
  child(Part::RightArm1, Part::Body, mirror(arm1_left));
  child(Part::RightArm2, Part::RightArm1, mirror(joints.arm2));
  p.tip_left = w[index(Part::LeftArm2)].apply({rig.arm2_length, 0, 0});
  p.tip_right = w[index(Part::RightArm2)].apply({-rig.arm2_length, 0, 0});
  return p;
}

}  // namespace wingbeat::motion
