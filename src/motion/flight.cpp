#include "motion/flight.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "motion/attitude.h"
#include "motion/fast_math.h"
#include "motion/head_tail.h"
#include "motion/mode_choice.h"
#include "motion/phase.h"
#include "motion/power.h"
#include "motion/timing.h"

namespace wingbeat::motion {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr int kMaxBlendDepth = 16;

struct ArmJoints {
  glm::dquat arm1, arm2;  // left wing
};

[[gnu::always_inline]] inline ArmJoints joints_of(const WingAngles& a) {
  return {joint_rotation(a.arm1_flap, a.arm1_sweep, true),
          joint_rotation(a.arm2_flap, a.arm2_sweep, true)};
}

// The wing phase φ ∈ [0, 2π) with its sine and cosine, shared by every mode
// a pose evaluates.
struct Phase {
  double phi, sin_phi, cos_phi;
};

// A mode's angles at the phase, the flaps times the flight's amplitude
// (the keyframe baseline's two key poses stay as keyed).
WingAngles scaled_angles(Mode mode, const Phase& ph, double amplitude) {
  WingAngles a = wing_angles(mode, ph.phi, ph.sin_phi, ph.cos_phi);
  if (mode != Mode::Keyframe) {
    a.arm1_flap *= amplitude;
  }
  return a;
}

ArmJoints pure_joints(Mode mode, const Phase& ph, double amplitude) {
  return joints_of(scaled_angles(mode, ph, amplitude));
}

// The pose of event e at blend weight alpha, recursively blending from the
// pose that was shown when e began (spec §7: no jump on a change of target).
// `target` is pure_joints(f.events[e].target, ph, amplitude).
ArmJoints blended_joints(const Flight& f, int e, double alpha, const Phase& ph,
                         const ArmJoints& target, double amplitude, int depth = 0) {
  if (e == 0 || alpha >= 1) return target;
  const double src_alpha = f.events[e].source_alpha;
  const ArmJoints prev = pure_joints(f.events[e - 1].target, ph, amplitude);
  const ArmJoints source =
      (e - 1 == 0 || src_alpha >= 1 || depth >= kMaxBlendDepth)
          ? prev
          : blended_joints(f, e - 1, src_alpha, ph, prev, amplitude, depth + 1);
  return {nlerp(source.arm1, target.arm1, alpha), nlerp(source.arm2, target.arm2, alpha)};
}

// q · (a, 0, 0), as glm's q * v computes it, without the zero products.
inline glm::dvec3 rotate_x_axis(const glm::dquat& q, double a) {
  const double uv_y = q.z * a, uv_z = -(a * q.y);  // uv = q.xyz × v
  const double uuv_x = q.y * uv_z - uv_y * q.z, uuv_y = -(uv_z * q.x), uuv_z = q.x * uv_y;
  return {a + uuv_x * 2, (uv_y * q.w + uuv_y) * 2, (uv_z * q.w + uuv_z) * 2};
}

// (a, 0, 0, b) · q: a rotation about Z (the stroke offset) times q, as glm's
// product computes it, without the zero products.
inline glm::dquat z_rotation_times(double a, double b, const glm::dquat& q) {
  return {a * q.w - b * q.z, a * q.x - b * q.y, a * q.y + b * q.x, a * q.z + b * q.w};
}

glm::dvec3 heading_step(double heading, double metres) {
  return metres / 3.0 * glm::dvec3(std::sin(heading), 0, std::cos(heading));
}

// Mirror of a left-wing joint rotation for the right wing (reflection x → −x).
glm::dquat mirror(const glm::dquat& q) {
  return {q.w, q.x, -q.y, -q.z};
}

// Extends the last of `spans` to `t`, or starts a new one when the last
// ended more than a step before.
void add_to_spans(std::vector<std::pair<double, double>>& spans, double t, double step) {
  if (spans.empty() || spans.back().second < t - 1.5 * step) spans.push_back({t, t});
  spans.back().second = t;
}

// The shown bank (the clamped coordinated turn, averaged) into f.bank_table,
// and the stretches where the bank the turn needs, averaged alike, is more
// than the species' max_bank into f.limited_spans (the record's `limited`).
// `directions` gets the route's direction at each step, for the tables after
// it. The scratch is kept per thread: a flock plans 100 000 birds in turn.
void plan_bank(Flight& f, double t0, double t1, double step, std::vector<glm::dvec3>& directions) {
  const int n = static_cast<int>(std::ceil((t1 - t0) / step)) + 1;
  const double limit = f.desc.species.max_bank_rad;
  thread_local std::vector<double> needed, clamped, asked;
  needed.resize(n);
  clamped.resize(n);
  directions.resize(n);
  for (int i = 0; i < n; ++i) {
    const RouteSample r = sample_route(f, t0 + i * step);
    directions[i] = r.direction;
    needed[i] = coordinated_turn_bank_needed(f, r);
    clamped[i] = std::clamp(needed[i], -limit, limit);
  }
  const int w = std::max(1, static_cast<int>(kBankSmoothing / step));
  moving_average(clamped, w, f.bank_table);
  moving_average(needed, w, asked);
  for (int i = 0; i < n; ++i)
    if (std::abs(asked[i]) > limit) add_to_spans(f.limited_spans, t0 + i * step, step);
}

// The stretches where the route climbs more steeply than the species'
// max_climb, on the bank table's steps (the record's `limited`).
void plan_climb_limit(Flight& f, const std::vector<glm::dvec3>& directions) {
  const double limit = std::tan(f.desc.species.max_climb_rad);
  for (std::size_t i = 0; i < directions.size(); ++i) {
    const glm::dvec3& d = directions[i];
    if (d.y > limit * std::hypot(d.x, d.z))
      add_to_spans(f.climb_spans, f.bank_t0 + static_cast<double>(i) * f.bank_step, f.bank_step);
  }
}

// No glide in a take-off or landing (src/motion/takeoff_landing.h): the bird
// beats there. A glide goes with its blend back (events in pairs), so a pair
// is kept only if it starts after the take-off and is flapping fully again
// before the landing; the next pair then starts from flapping as before.
void drop_glides_in_ends(Flight& f) {
  std::vector<GlideEvent> kept;
  const double landing = f.ends.landing ? f.ends.arrive - f.ends.decel : 1e300;
  for (size_t i = 0; i < f.glides.size(); ++i) {
    const GlideEvent& in = f.glides[i];
    const bool paired = in.glide && i + 1 < f.glides.size() && !f.glides[i + 1].glide;
    const double flapping = paired ? f.glides[i + 1].start + 1 / f.glides[i + 1].rate : 1e300;
    if (!in.glide || (in.start >= f.ends.accel && flapping <= landing)) {
      kept.push_back(in);
      continue;
    }
    if (paired) ++i;  // the blend back goes with its glide
  }
  f.glides = std::move(kept);
}

}  // namespace

constexpr NameTable<Model, 3> kModelNames = {
    {{Model::Paper, "paper"}, {Model::Natural, "natural"}, {Model::Keyframe, "keyframe"}}};

std::string_view model_name(Model model) {
  return name_in(kModelNames, model);
}

std::optional<Model> parse_model(std::string_view name) {
  return parse_in(kModelNames, name);
}

FlightStyle effective_flight_style(const FlightDesc& desc) {
  if (desc.model != Model::Natural || desc.in_place || desc.forced_mode || desc.frozen_phase_rad)
    return FlightStyle::Flap;
  const double speed = desc.speed_mps > 0 ? desc.speed_mps : desc.species.cruise_mps;
  return desc.flight_style == FlightStyle::Auto ? species_flight_style(desc.species, speed)
                                                : desc.flight_style;
}

Flight plan(const FlightDesc& desc, const Clip& clip) {
  // In place: a 1 m straight stand-in route along the heading keeps every
  // route query defined (straight, so no turn and no bank).
  Flight f(desc.in_place ? Route::from_control_points(
                               {desc.position, desc.position + heading_step(desc.heading_rad, 1),
                                desc.position + heading_step(desc.heading_rad, 2),
                                desc.position + heading_step(desc.heading_rad, 3)})
                         : Route::make(desc.route_kind, desc.route_points, desc.route_tables));
  f.desc = static_cast<const FlightSetup&>(desc);  // model and in_place go to f.hot
  f.clip = clip;
  const double frequency_hz = desc.frequency_hz.value_or(desc.species.wingbeat_hz);
  // The arm1 joint's fixed dihedral offset (natural: the species' stroke
  // offset, else none), the same at every instant.
  const glm::dquat stroke_offset =
      joint_rotation(desc.model == Model::Natural ? desc.species.stroke_offset_rad : 0.0, 0, true);
  // What pose() reads, together (PoseConstants); mode choice samples the
  // route through it too, so it is filled first.
  PoseConstants& h = f.hot;
  const Rig& rig = desc.species.rig;
  h.head = rig.pivot[index(Part::Head)];
  h.tail = rig.pivot[index(Part::Tail)];
  h.left_shoulder = rig.pivot[index(Part::LeftArm1)];
  h.right_shoulder = rig.pivot[index(Part::RightArm1)];
  h.left_wrist_x = rig.pivot[index(Part::LeftArm2)].x;
  h.right_wrist_x = rig.pivot[index(Part::RightArm2)].x;
  h.arm2_length = rig.arm2_length;
  h.stroke_w = stroke_offset.w;
  h.stroke_z = stroke_offset.z;
  // φ = 2π f τ + offset (spec §3); a frozen phase stops at its value.
  h.phase_rate = desc.frozen_phase_rad ? 0.0 : kTwoPi * frequency_hz;
  h.phase_base = desc.frozen_phase_rad ? *desc.frozen_phase_rad + desc.phase_offset_rad
                                       : desc.phase_offset_rad;
  // The blend timeline runs in frames for paper, seconds otherwise.
  h.timeline_scale = desc.model == Model::Paper ? clip.fps : 1.0;
  h.timeline_lead = desc.model == Model::Paper ? 1.0 : 0.0;
  h.speed_mps = desc.speed_mps > 0 ? desc.speed_mps : desc.species.cruise_mps;
  h.amplitude = desc.model == Model::Natural ? desc.species.stroke_amplitude : 1.0;
  h.model = desc.model;
  h.in_place = desc.in_place;
  // Take-off and landing (natural, on a route): the speed as a function of
  // time, planned before anything samples the route by time.
  if (desc.model == Model::Natural && !desc.in_place && (desc.takeoff || desc.landing))
    f.ends = plan_ends(desc.takeoff, desc.landing, f.route.length(), h.speed_mps);
  f.events = choose_modes(f);
  if (desc.model == Model::Natural) {
    // One second either side covers any shutter interval.
    f.bank_t0 = -1.0;
    const double t1 = clip.duration() + 1.0;
    f.bank_step = std::max(sample_step(f), (t1 - f.bank_t0) / 2e5);
    thread_local std::vector<glm::dvec3> directions;
    plan_bank(f, f.bank_t0, t1, f.bank_step, directions);
    plan_climb_limit(f, directions);
    // Beats that follow the power required (power.h): deeper in a climb,
    // faster and deeper at low speed; before the bouts, which count beats.
    if (follows_power(f)) plan_power(f, directions);
  }
  plan_holds(f, effective_flight_style(desc));
  // No hold in a take-off or landing: the bird beats there; a bounding bird's
  // arcs follow the bounds that are left (plan_arcs takes them in pairs).
  if (f.ends.active()) {
    drop_glides_in_ends(f);
    if (f.hold_style == Style::Bound) f.arcs = plan_arcs(f.glides);
  }
  // The route holds its points (f.route.control_points()): a second copy
  // here would be 1.3 KB a bird of a 100 000-bird flock (issue 15's memory).
  // Freed last: plan_holds seeds the bouts from the first point.
  std::vector<glm::dvec3>().swap(f.desc.route_points);
  return f;
}

namespace {

// pose()'s steps, in the order pose() takes them. Each is inlined into pose()
// (a flock evaluates millions of poses a second; a call per step would show).

// Bank (spec §6): paper from the route (eq. 4.9), natural from the smoothed
// coordinated-turn table, keyframe none.
[[gnu::always_inline]] inline double bank_at(const Flight& f, const RouteSample& r, double time) {
  switch (f.hot.model) {
    case Model::Paper:
      return paper_bank(f.route, r.u);
    case Model::Natural: {
      // The next frame of a clip reads a little further on: ask for that
      // line now (a hint only, no effect on the result).
      const double x = std::clamp((time - f.bank_t0) / f.bank_step, 0.0,
                                  static_cast<double>(f.bank_table.size() - 1));
      __builtin_prefetch(
          &f.bank_table[std::min(static_cast<size_t>(x) + 16, f.bank_table.size() - 1)]);
      return sampled_at(f.bank_table, f.bank_t0, f.bank_step, time);
    }
    case Model::Keyframe:
      break;
  }
  return 0;
}

// The phase (phase.h) with its sine and cosine.
[[gnu::always_inline]] inline Phase phase_at(const Flight& f, double time) {
  Phase ph{wing_phase(f, time), 0, 1};
  fast::sincos(ph.phi, ph.sin_phi, ph.cos_phi);
  return ph;
}

// The wing (spec §4, §7): event e's pure angles, blended from the pose shown
// when e began while α < 1, the flaps times `amplitude`; `left_wing` gets the
// angles the record shows.
struct Wing {
  ArmJoints joints;
  WingAngles left_wing;
  bool blending;
};
[[gnu::always_inline]] inline Wing wing_at(const Flight& f, int e, double alpha, const Phase& ph,
                                           double amplitude) {
  const bool blending = e > 0 && alpha < 1;
  const WingAngles target = scaled_angles(f.events[e].target, ph, amplitude);
  Wing w{
      blending ? blended_joints(f, e, alpha, ph, joints_of(target), amplitude) : joints_of(target),
      target, blending};  // unblended: the exact equation values
  if (blending) {
    decompose_joint(w.joints.arm1, w.left_wing.arm1_flap, w.left_wing.arm1_sweep);
    decompose_joint(w.joints.arm2, w.left_wing.arm2_flap, w.left_wing.arm2_sweep);
  }
  return w;
}

// Forward kinematics (spec §2): Body → Head, Tail, Arm1 → Arm2, and the tips.
struct Kinematics {
  std::array<RigidTransform, kPartCount> part_to_world;
  glm::dvec3 tip_left, tip_right;
};
[[gnu::always_inline]] inline Kinematics forward_kinematics(const PoseConstants& h,
                                                            const glm::dquat& body,
                                                            const glm::dvec3& origin,
                                                            const ArmJoints& joints) {
  // The stroke offset is a rotation about Z: (w, 0, 0, z).
  const glm::dquat arm1_left = z_rotation_times(h.stroke_w, h.stroke_z, joints.arm1);
  // Head and tail are fixed to the body: its rotation, at their pivots (the
  // product with an identity rotation would only cost time).
  const glm::dvec3 head = body * h.head + origin;
  const glm::dvec3 tail = body * h.tail + origin;
  // Each arm: Arm1 at the shoulder in Body's frame, Arm2 at the wrist, a
  // distance along Arm1's +X (−X on the right), the tip as far along Arm2's.
  const glm::dquat left1 = body * arm1_left;
  const glm::dvec3 left1_at = body * h.left_shoulder + origin;
  const glm::dquat left2 = left1 * joints.arm2;
  const glm::dvec3 left2_at = rotate_x_axis(left1, h.left_wrist_x) + left1_at;
  const glm::dquat right1 = body * mirror(arm1_left);
  const glm::dvec3 right1_at = body * h.right_shoulder + origin;
  const glm::dquat right2 = right1 * mirror(joints.arm2);
  const glm::dvec3 right2_at = rotate_x_axis(right1, h.right_wrist_x) + right1_at;
  return {{{{body, origin},
            {body, head},
            {body, tail},
            {left1, left1_at},
            {left2, left2_at},
            {right1, right1_at},
            {right2, right2_at}}},
          rotate_x_axis(left2, h.arm2_length) + left2_at,
          rotate_x_axis(right2, -h.arm2_length) + right2_at};
}

// A held pose blended over the flapping wing by weight g (eq. 4.10's nlerp);
// g = 1 shows the held pose's angles.
inline void apply_held(const WingAngles& pose, double g, Wing& wing) {
  const ArmJoints held = joints_of(pose);
  if (g >= 1) {
    wing.joints = held;
    wing.left_wing = pose;
    return;
  }
  wing.joints = {nlerp(wing.joints.arm1, held.arm1, g), nlerp(wing.joints.arm2, held.arm2, g)};
  decompose_joint(wing.joints.arm1, wing.left_wing.arm1_flap, wing.left_wing.arm1_sweep);
  decompose_joint(wing.joints.arm2, wing.left_wing.arm2_flap, wing.left_wing.arm2_sweep);
}

// Intermittent flight (docs/motion-beyond.md): the held pose — eqs.
// 4.4–4.5's held wings with a slight dihedral, or a bound's folded wings —
// blended over the flapping wing by the hold weight g (spec §7's nlerp).
inline void apply_glide(const Flight& f, const Phase& ph, double g, Wing& wing) {
  WingAngles glide;
  if (f.hold_style == Style::Bound) {
    glide = {kFoldArm1Flap, kFoldArm2Flap, kFoldArm1Sweep, kFoldArm2Sweep};
  } else {
    glide = wing_angles(Mode::Descent, ph.phi, ph.sin_phi, ph.cos_phi);
    glide.arm1_flap = f.glide_arm1_flap;
  }
  apply_held(glide, g, wing);
}

// Take-off and landing (src/motion/takeoff_landing.h) at one instant: how
// slow, which end, the flap amplitude's factor, the pitch-up and the flare.
struct EndsNow {
  double slowness = 0;  // w = 1 − v/U inside an end
  int which = 0;        // 0 none, 1 take-off, 2 landing
  double amplitude = 1, pitch_up = 0, flare = 0;
};
inline EndsNow ends_now(const Flight& f, double time) {
  EndsNow n;
  if (!f.ends.active()) return n;
  n.slowness = ends_slowness(f.ends, time, n.which);
  n.amplitude = 1 + (kEndsAmplitude - 1) * n.slowness;
  // Take-off: the pitch falls with the slowness w; landing: it rises
  // linearly in time over the deceleration, √w = 1 − r/T, to be high
  // through the flare.
  n.pitch_up = n.which == 1 ? kTakeoffPitch * n.slowness : kLandingPitch * std::sqrt(n.slowness);
  n.flare = flare_weight(f.ends, time);
  return n;
}

// The flare (takeoff_landing.h): wings spread forward and high, the hand in
// line, as a landing bird brakes; its inner-wing flap before the stroke
// offset, so that the wing stands kFlareElevation above the body's plane.
inline WingAngles flare_pose(const Flight& f) {
  return {kFlareElevation - f.desc.species.stroke_offset_rad, 0, kFlareArm1Sweep, kFlareArm2Sweep};
}

// Head and tail (src/motion/head_tail.h) for the natural model on a route:
// the head's world rotation and the tail's joint replace the body's at
// their pivots.
inline void pose_head_and_tail(const Flight& f, const BodyMotion& m, const glm::dquat& body,
                               Kinematics& k, BirdState& s) {
  if (f.hot.model != Model::Natural || f.hot.in_place) return;
  const HeadTail ht = head_and_tail(m);
  k.part_to_world[index(Part::Head)].rotation = ht.head_world;
  k.part_to_world[index(Part::Tail)].rotation = body * ht.tail_joint;
  s.tail_pitch = ht.tail_pitch;
  s.tail_spread = ht.tail_spread;
}

// Where the bird is and how it flies there (spec §4–§6): the route's sample,
// heading, climb (clamped to the species' steepest) and bank.
struct Course {
  RouteSample r;
  double horizontal, heading, climb, bank;
  bool steep;
};
[[gnu::always_inline]] inline Course course_at(const Flight& f, double time) {
  const PoseConstants& h = f.hot;
  Course c;
  // sample_route, its arc-length case on the constants above.
  c.r = h.model != Model::Paper && !h.in_place && !f.ends.active()
            ? sample_at_distance(f.route, h.speed_mps, time)
            : sample_route(f, time);
  const glm::dvec3& d = c.r.direction;
  // A unit vector's components cannot overflow: no need for hypot's care.
  c.horizontal = std::sqrt(d.x * d.x + d.z * d.z);
  c.heading = heading_at(f.route, c.r.u, d, c.horizontal);
  c.climb = climb_of(d, c.horizontal);
  // A climb steeper than the species' (docs/motion-beyond.md, "Limits"): the
  // body takes its steepest and flies the route on.
  c.steep = !f.climb_spans.empty() && c.climb > f.desc.species.max_climb_rad;
  if (c.steep) c.climb = f.desc.species.max_climb_rad;
  c.bank = bank_at(f, c.r, time);
  return c;
}

// The wing at one instant: the phase, the mode event in force and its blend
// weight α (spec §7), the flap amplitude, the joints with any hold or flare
// blended over them, and the style the record shows.
struct WingNow {
  Phase ph;
  int e;
  double alpha, amplitude;
  Wing wing;
  Style style;
};
[[gnu::always_inline]] inline WingNow wing_now(const Flight& f, double time, const EndsNow& ends) {
  const PoseConstants& h = f.hot;
  const Phase ph = phase_at(f, time);
  // The timeline runs in frames for paper, seconds otherwise.
  double alpha = 1;
  const int e = event_at(f, time * h.timeline_scale, alpha);
  // The flap amplitude: the species' Strouhal factor, times the power
  // required's where the beats follow it (power.h), times a take-off's or
  // landing's harder beats (takeoff_landing.h).
  const double amplitude =
      h.amplitude * ends.amplitude * power_amplitude(f.power_table, f.bank_t0, f.bank_step, time);
  WingNow w{ph, e, alpha, amplitude, wing_at(f, e, alpha, ph, amplitude), Style::Flap};
  if (!f.glides.empty()) {
    bool gliding = false;
    const double g = glide_weight(f.glides, time, gliding);
    if (gliding) w.style = f.hold_style;
    if (g > 0) apply_glide(f, ph, g, w.wing);
  }
  if (ends.which != 0) w.style = ends.which == 1 ? Style::Takeoff : Style::Landing;
  if (ends.flare > 0) apply_held(flare_pose(f), ends.flare, w.wing);
  return w;
}

// The body's rotation (spec §6). Where the heading is the direction's own
// (not borrowed from a nearby point of a vertical stretch), it comes from
// the direction. A take-off or landing pitches the nose up beyond the climb.
[[gnu::always_inline]] inline glm::dquat body_at(const Course& c, const EndsNow& ends) {
  return c.horizontal > 1e-9 && !c.steep && ends.pitch_up == 0
             ? body_rotation(c.r.direction, c.horizontal, c.bank)
             : body_rotation(c.heading, c.climb + ends.pitch_up, c.bank);
}

}  // namespace

Pose pose(const Flight& f, double time) {
  // The record and the transforms are built in locals and the Pose made from
  // them, member by member, at the end: filling a default-constructed Pose
  // first would store its 600 bytes twice.
  const Course c = course_at(f, time);
  const EndsNow ends = ends_now(f, time);
  const WingNow w = wing_now(f, time, ends);
  const glm::dquat body = body_at(c, ends);
  // A bounding body's ballistic arc about the route (glide_plan.h).
  glm::dvec3 position = c.r.position;
  if (!f.arcs.empty()) position.y += arc_offset(f.arcs, time);
  Kinematics k = forward_kinematics(f.hot, body, position, w.wing.joints);
  // Most flights have no limited stretch: no call for them.
  const bool limited = c.steep || (!f.limited_spans.empty() && limited_at(f, time));
  BirdState head_tail_state;
  const double slowness = std::max(0.0, 1 - c.r.speed / f.desc.species.cruise_mps);
  pose_head_and_tail(
      f,
      {c.heading, c.climb, c.bank, ends.pitch_up, std::max(slowness, ends.slowness),
       ends.which == 1 ? ends.slowness : 0, ends.which == 2 ? ends.slowness : 0, ends.flare},
      body, k, head_tail_state);
  const bool blending = w.wing.blending;
  return Pose{BirdState{.time = time,
                        .u = c.r.u,
                        .position = position,
                        .speed = c.r.speed,
                        .heading = c.heading,
                        .climb = c.climb,
                        .bank = c.bank,
                        .mode = f.events[w.e].target,
                        .from_mode =
                            blending ? std::optional<Mode>(f.events[w.e - 1].target) : std::nullopt,
                        .alpha = blending ? w.alpha : 0.0,
                        .phase = w.ph.phi,
                        .left_wing = w.wing.left_wing,
                        .amplitude = w.amplitude,
                        .style = w.style,
                        .tail_pitch = head_tail_state.tail_pitch,
                        .tail_spread = head_tail_state.tail_spread,
                        .limited = limited},
              k.part_to_world, k.tip_left, k.tip_right};
}

}  // namespace wingbeat::motion
