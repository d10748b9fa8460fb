// Motion core tests: the spec's check values, continuity, blending, mode
// choice, bank, timing and degenerate routes (spec §2–§11).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "motion/flight.h"
#include "motion/mode_choice.h"
#include "motion/route.h"
#include "motion/species.h"
#include "motion/wingbeat.h"

using namespace wingbeat::motion;
constexpr double kPi = std::numbers::pi;

namespace {

FlightDesc desc_for(Model model, std::vector<glm::dvec3> points, const char* species = "gull") {
  FlightDesc d;
  d.species = *find_species(species);
  d.model = model;
  d.route_points = std::move(points);
  return d;
}

// The paper's Fig. 5.2 hump: rises to the right, then descends.
std::vector<glm::dvec3> hump() { return {{0, 0, 0}, {10, 8, 0}, {20, 8, 0}, {30, 0, 0}}; }

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void expect_pose_finite(const Pose& p) {
  EXPECT_TRUE(finite(p.state.position));
  EXPECT_TRUE(std::isfinite(p.state.heading) && std::isfinite(p.state.climb) &&
              std::isfinite(p.state.bank));
  EXPECT_TRUE(finite(p.tip_left) && finite(p.tip_right));
  for (const RigidTransform& t : p.part_to_world) {
    EXPECT_TRUE(finite(t.translation));
    EXPECT_NEAR(glm::length(t.rotation), 1.0, 1e-9);
  }
}

}  // namespace

TEST(WingBeat, Eq41CheckValues) {
  EXPECT_NEAR(level_arm1_flap(3 * kPi / 4), -kPi / 6, 1e-12);
  EXPECT_NEAR(level_arm1_flap(7 * kPi / 4), -kPi / 6, 1e-12);
  EXPECT_NEAR(level_arm1_flap(kPi), -kPi / 3, 1e-12);
  EXPECT_NEAR(level_arm1_flap(kPi / 4), 0.0, 1e-12);
  EXPECT_NEAR(level_arm1_flap(5 * kPi / 4), -kPi / 3, 1e-12);
}

TEST(WingBeat, SineFunctionsCheckValues) {
  EXPECT_NEAR(level_arm2_flap(kPi / 2), -kPi / 3, 1e-12);       // −60°
  EXPECT_NEAR(level_arm2_flap(3 * kPi / 2), kPi / 6, 1e-12);    // +30°
  EXPECT_NEAR(ascent_arm1_flap(kPi / 2), -kPi / 3, 1e-12);      // g again
  EXPECT_NEAR(ascent_arm2_flap(kPi / 2), -4 * kPi / 9, 1e-12);  // −80°
  EXPECT_NEAR(ascent_arm2_flap(3 * kPi / 2), 5 * kPi / 18, 1e-12);  // +50°
  EXPECT_NEAR(descent_arm1_sweep(kPi / 2), kPi / 180, 1e-12);       // +1°
  EXPECT_NEAR(descent_arm1_sweep(3 * kPi / 2), -kPi / 180, 1e-12);
  EXPECT_NEAR(descent_arm2_sweep(kPi / 2), -kPi / 36, 1e-12);       // −5°
  EXPECT_NEAR(descent_arm2_sweep(3 * kPi / 2), kPi / 90, 1e-12);    // +2°
}

TEST(WingBeat, ModesDriveOnlyTheirNamedAngles) {
  const WingAngles d = wing_angles(Mode::Descent, 1.0);
  EXPECT_EQ(d.arm1_flap, 0.0);
  EXPECT_EQ(d.arm2_flap, 0.0);
  const WingAngles l = wing_angles(Mode::Level, 1.0);
  EXPECT_EQ(l.arm1_sweep, 0.0);
  EXPECT_EQ(l.arm2_sweep, 0.0);
}

TEST(WingBeat, PiecewiseFunctionsAreContinuousAtEveryBreakpoint) {
  struct F {
    const char* name;
    double (*fn)(double);
    std::vector<double> breaks;
  };
  const std::vector<F> fns = {
      {"level_arm1_flap", level_arm1_flap, {kPi / 2, kPi, 3 * kPi / 2, 2 * kPi}},
      {"level_arm2_flap", level_arm2_flap, {kPi, 2 * kPi}},
      {"ascent_arm2_flap", ascent_arm2_flap, {kPi, 2 * kPi}},
      {"descent_arm1_sweep", descent_arm1_sweep, {kPi, 2 * kPi}},
      {"descent_arm2_sweep", descent_arm2_sweep, {kPi, 2 * kPi}},
  };
  for (const F& f : fns)
    for (double b : f.breaks) {
      const double left = f.fn(b - 1e-12), right = f.fn(b == 2 * kPi ? 0.0 : b);
      EXPECT_LT(std::abs(left - right), 1e-9) << f.name << " at " << b;
    }
}

TEST(WingBeat, Eq41AsPrintedWouldJump) {
  // The failing case the fix removes: the printed last piece −(2/3)φ − (4/3)π
  // differs from −π/3 by 2π at φ = 3π/2.
  const double printed = -(2.0 / 3.0) * (3 * kPi / 2) - (4.0 / 3.0) * kPi;
  EXPECT_GT(std::abs(printed - level_arm1_flap(3 * kPi / 2 - 1e-12)), 6.0);
}

TEST(Species, PennycuickGivesTheHerringGullFrequency) {
  EXPECT_NEAR(pennycuick_frequency(1.1, 1.4, 9), 3.6, 0.05);
  const Species custom = custom_species(*find_species("gull"), 1.1, 1.4, 9);
  EXPECT_NEAR(custom.wingbeat_hz, 3.6, 0.05);
}

TEST(Species, FivePresetsWithTheirSpanOnTheRig) {
  ASSERT_EQ(species_presets().size(), 5u);
  for (const Species& s : species_presets()) {
    const double half = s.rig.pivot[index(Part::LeftArm1)].x + s.rig.arm1_length + s.rig.arm2_length;
    EXPECT_NEAR(2 * half, s.span_m, 1e-9) << s.name;
  }
  EXPECT_EQ(find_species("dodo"), nullptr);
}

TEST(Blend, NlerpEndpointsAreExact) {
  const glm::dquat a = joint_rotation(0.3, 0.1, true), b = joint_rotation(-0.8, -0.05, true);
  const glm::dquat q0 = nlerp(a, b, 0), q1 = nlerp(a, b, 1);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(q0[i], a[i], 1e-15);
    EXPECT_NEAR(q1[i], b[i], 1e-15);
  }
  for (double t = 0; t <= 1.0; t += 0.125) EXPECT_NEAR(glm::length(nlerp(a, b, t)), 1.0, 1e-12);
}

TEST(Blend, TakesTheShortWayRound) {
  const glm::dquat a = glm::angleAxis(0.2, glm::dvec3(0, 0, 1));
  const glm::dquat b = -glm::angleAxis(0.6, glm::dvec3(0, 0, 1));  // same rotation, far hemisphere
  ASSERT_LT(glm::dot(a, b), 0);
  const glm::dquat mid = nlerp(a, b, 0.5);
  EXPECT_NEAR(glm::angle(mid), 0.4, 1e-3);  // halfway between 0.2 and 0.6 rad
}

TEST(Blend, DecomposeInvertsJointRotation) {
  double flap, sweep;
  decompose_joint(joint_rotation(-1.2, 0.07, true), flap, sweep);
  EXPECT_NEAR(flap, -1.2, 1e-12);
  EXPECT_NEAR(sweep, 0.07, 1e-12);
}

TEST(ModeChoice, NaturalOnTheHumpAscendsThenLevelsThenDescends) {
  const Clip clip{24, 120};
  const Flight f = plan(desc_for(Model::Natural, hump()), clip);
  std::vector<Mode> order;
  for (int k = 1; k <= clip.frame_count; ++k) {
    const Mode m = pose(f, clip.time_of_frame(k)).state.mode;
    if (order.empty() || order.back() != m) order.push_back(m);
  }
  const std::vector<Mode> expected = {Mode::Ascent, Mode::Level, Mode::Descent};
  EXPECT_EQ(order, expected);
}

TEST(ModeChoice, PaperOnTheHumpDescendsThroughout) {
  const Clip clip{24, 120};
  const Flight f = plan(desc_for(Model::Paper, hump()), clip);
  for (int k = 1; k <= clip.frame_count; ++k) {
    const BirdState s = pose(f, clip.time_of_frame(k)).state;
    EXPECT_EQ(s.mode, Mode::Descent) << "frame " << k;
    EXPECT_FALSE(s.from_mode.has_value());
  }
}

TEST(ModeChoice, HysteresisStopsFlickerAtTheThreshold) {
  // Direction y oscillating just around 0.05 switches once, not every sample.
  Mode m = Mode::Level;
  int switches = 0;
  for (int i = 0; i < 100; ++i) {
    const Mode next = natural_mode(0.05 + ((i % 2) ? 0.005 : -0.005), m);
    switches += next != m;
    m = next;
  }
  EXPECT_EQ(switches, 1);
}

TEST(Blend, NaturalBlendsLastTheSameTimeAt30And60Fps) {
  auto blend_seconds = [](double fps) {
    const Clip clip{fps, static_cast<int>(5 * fps)};
    const Flight f = plan(desc_for(Model::Natural, hump()), clip);
    int blending = 0;
    for (int k = 1; k <= clip.frame_count; ++k)
      blending += pose(f, clip.time_of_frame(k)).state.from_mode.has_value();
    return blending / fps;
  };
  const double at30 = blend_seconds(30), at60 = blend_seconds(60);
  EXPECT_GT(at30, 0.5);  // blends do happen on the hump
  EXPECT_NEAR(at30, at60, 1.0 / 30);
}

TEST(Blend, PaperAlphaGrowsOneStepPerFrameFromTheFirstFrame) {
  // A route that is level (a_y = 0) and then climbs: the paper rule switches
  // to ascent, α = 0.036 on the first frame of the blend, +0.036 each frame.
  const Clip clip{60, 200};
  const Flight f = plan(desc_for(Model::Paper, {{0, 0, 0}, {10, 0, 0}, {20, 0, 0}, {30, 30, 0}}), clip);
  int first = -1;
  for (int k = 1; k <= clip.frame_count && first < 0; ++k)
    if (pose(f, clip.time_of_frame(k)).state.from_mode) first = k;
  ASSERT_GT(first, 0);
  EXPECT_NEAR(pose(f, clip.time_of_frame(first)).state.alpha, 0.036, 1e-9);
  EXPECT_NEAR(pose(f, clip.time_of_frame(first + 10)).state.alpha, 0.396, 1e-9);
}

TEST(Blend, AChangeOfTargetStartsFromThePoseShown) {
  // Hump natural flight: around every event, the pose changes by at most a
  // small step between neighbouring instants (no jump to another pose).
  const Clip clip{60, 300};
  const Flight f = plan(desc_for(Model::Natural, hump()), clip);
  ASSERT_GT(f.events.size(), 1u);
  for (size_t e = 1; e < f.events.size(); ++e) {
    const double t = f.events[e].start;
    if (t > clip.duration()) break;
    const Pose before = pose(f, t - 1e-6), after = pose(f, t + 1e-6);
    const double jump = glm::length(before.tip_left - after.tip_left);
    EXPECT_LT(jump, 0.05 * f.desc.species.span_m) << "event " << e;
  }
}

TEST(Bank, InnerWingtipIsLowerInLeftAndRightTurns) {
  // Level turns on uneven control points, so that paper's eq. 4.9 (which
  // banks by the tangential acceleration) gives a bank too.
  const std::vector<glm::dvec3> left = {{0, 10, 0}, {0, 10, 4}, {2, 10, 30}, {30, 10, 30}};
  std::vector<glm::dvec3> right = left;
  for (auto& p : right) p.x = -p.x;
  for (Model model : {Model::Natural, Model::Paper}) {
    for (int side = 0; side < 2; ++side) {
      const Clip clip{24, 96};
      const Flight f = plan(desc_for(model, side == 0 ? left : right), clip);
      int checked = 0;
      for (int k = 10; k < 80; k += 5) {
        const Pose p = pose(f, clip.time_of_frame(k));
        if (std::abs(p.state.bank) < 0.02) continue;
        // Left turn: heading turns towards +X (the bird's left) → left tip lower.
        const double inner_minus_outer =
            side == 0 ? p.tip_left.y - p.tip_right.y : p.tip_right.y - p.tip_left.y;
        EXPECT_LT(inner_minus_outer, 0) << model_name(model) << (side ? " right" : " left") << " frame " << k;
        ++checked;
      }
      EXPECT_GT(checked, 3) << model_name(model);
    }
  }
}

TEST(Timing, NaturalKeepsTheSpeedWherePaperDoesNot) {
  // Control points bunched at the start: uniform t crawls there, then races.
  const std::vector<glm::dvec3> uneven = {{0, 5, 0}, {0.5, 5, 0.4}, {2, 5, 1.5}, {40, 5, 8}};
  const Clip clip{24, 72};
  auto step_lengths = [&](Model model) {
    FlightDesc d = desc_for(model, uneven);
    d.speed_mps = 12;
    Clip c = clip;
    const Flight f = plan(d, c);
    if (model == Model::Natural) c.frame_count = static_cast<int>(f.route.length() / 12 * 24);
    std::vector<double> steps;
    for (int k = 1; k < c.frame_count; ++k)
      steps.push_back(glm::length(pose(f, c.time_of_frame(k + 1)).state.position -
                                  pose(f, c.time_of_frame(k)).state.position));
    return steps;
  };
  for (double s : step_lengths(Model::Natural)) EXPECT_NEAR(s, 12.0 / 24, 0.005 * 12.0 / 24);
  const auto paper = step_lengths(Model::Paper);
  const auto [lo, hi] = std::minmax_element(paper.begin(), paper.end());
  EXPECT_GT((*hi - *lo) / *hi, 0.2);
}

TEST(Degenerate, CoincidentAndVerticalRoutesGiveFinitePoses) {
  const std::vector<std::vector<glm::dvec3>> routes = {
      {{0, 0, 0}, {0, 0, 0}, {5, 0, 5}, {5, 0, 5}},  // coincident end pairs
      {{0, 0, 0}, {0, 5, 0}, {0, 10, 0}, {0, 15, 0}},  // vertical
      {{0, 0, 0}, {0, 0, 10}, {0, 5, 10}, {0, 10, 10}, {0, 10, 10}, {0, 10, 10}, {0, 10, 10}},
      {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 2, 1}},  // three repeated points
  };
  for (Model model : {Model::Natural, Model::Paper, Model::Keyframe})
    for (const auto& r : routes) {
      const Clip clip{24, 48};
      const Flight f = plan(desc_for(model, r), clip);
      for (double t = -0.2; t <= clip.duration() + 0.2; t += 1.0 / 48) expect_pose_finite(pose(f, t));
    }
}

TEST(Degenerate, ARouteOfOneRepeatedPointIsAClearError) {
  EXPECT_THROW(Route::from_control_points({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}}), RouteError);
  try {
    Route::from_control_points({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}});
    FAIL();
  } catch (const RouteError& e) {
    EXPECT_STREQ(e.what(), "needs 4 or 3n+1 points, got 5");
  }
}

TEST(Pose, IsAPureFunctionOfTime) {
  const Clip clip{24, 120};
  const Flight f = plan(desc_for(Model::Natural, hump()), clip);
  const Pose a = pose(f, 2.5);
  for (double t : {4.0, 0.1, 3.3}) (void)pose(f, t);
  const Pose b = pose(f, 2.5);
  EXPECT_EQ(a.tip_left, b.tip_left);
  EXPECT_EQ(a.state.alpha, b.state.alpha);
}

TEST(Pose, UnblendedAnglesEqualTheEquations) {
  const Clip clip{24, 120};
  const Flight f = plan(desc_for(Model::Paper, hump()), clip);
  const BirdState s = pose(f, 1.0).state;
  EXPECT_EQ(s.left_wing.arm2_sweep, descent_arm2_sweep(s.phase));
  EXPECT_EQ(s.left_wing.arm1_sweep, descent_arm1_sweep(s.phase));
}

TEST(Waypoints, CurvePassesThroughEveryWaypoint) {
  const std::vector<glm::dvec3> w = {{0, 0, 0}, {5, 2, 3}, {9, 1, 8}, {12, 4, 4}};
  const Route r = Route::through_waypoints(w);
  ASSERT_EQ(r.segment_count(), 3);
  for (size_t i = 0; i < w.size(); ++i)
    EXPECT_LT(glm::length(r.position(double(i) / 3) - w[i]), 1e-12);
}

TEST(InPlace, FlapsWithoutMovingAndHoldsAFrozenPose) {
  FlightDesc d;
  d.species = *find_species("buzzard");
  d.in_place = true;
  d.position = {1, 2, 3};
  d.heading_rad = kPi / 2;
  d.forced_mode = Mode::Ascent;
  const Clip clip{24, 48};
  const Flight f = plan(d, clip);
  double lo = 1e9, hi = -1e9;
  for (int k = 1; k <= clip.frame_count; ++k) {
    const Pose p = pose(f, clip.time_of_frame(k));
    EXPECT_EQ(p.state.position, d.position);
    EXPECT_EQ(p.state.mode, Mode::Ascent);
    EXPECT_NEAR(p.state.heading, kPi / 2, 1e-12);
    EXPECT_EQ(p.state.bank, 0.0);
    lo = std::min(lo, p.tip_left.y), hi = std::max(hi, p.tip_left.y);
  }
  EXPECT_GT(hi - lo, 0.3 * d.species.span_m);  // the wings do beat
  d.frozen_phase_rad = kPi / 2;
  const Flight still = plan(d, clip);
  EXPECT_EQ(pose(still, 0.1).tip_left, pose(still, 1.7).tip_left);
  EXPECT_NEAR(pose(still, 0.3).state.left_wing.arm2_flap, ascent_arm2_flap(kPi / 2), 1e-12);
}
