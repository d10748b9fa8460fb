// The batched poses (motion/pose_batch.h) against pose(): every bird of
// every scene in scenes/ and tests/flock_scenes/, at every frame and at the
// renderer's shutter steps around it, in batches that mix birds and times as
// the bench (every bird at one time) and World::update (each bird at its
// steps) make them. Every transform, wingtip and record field must agree
// within 1e-9, on each SIMD target this CPU has (AVX-512, AVX2, SSE4 and
// the x86-64 baseline's one-lane fallback, forced one at a time); the common lanes must be the SIMD
// path's, not pose()'s.
#include "motion/pose_batch.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "motion/mode_choice.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace wingbeat;
using wingbeat::testing::source_path;

namespace {

constexpr double kTolerance = 1e-9;

// The largest difference between two poses over every number they hold;
// infinite where a discrete field (mode, from-mode, style, limited) differs
// or one is NaN and the other not.
double pose_difference(const motion::Pose& a, const motion::Pose& b) {
  double worst = 0;
  auto d = [&](double x, double y) {
    if (std::isnan(x) != std::isnan(y)) worst = INFINITY;
    if (!std::isnan(x)) worst = std::max(worst, std::abs(x - y));
  };
  auto d3 = [&](const glm::dvec3& x, const glm::dvec3& y) {
    for (int i = 0; i < 3; ++i) d(x[i], y[i]);
  };
  for (int p = 0; p < motion::kPartCount; ++p) {
    const motion::RigidTransform &x = a.part_to_world[p], &y = b.part_to_world[p];
    for (int i = 0; i < 4; ++i) d(x.rotation[i], y.rotation[i]);
    d3(x.translation, y.translation);
  }
  d3(a.tip_left, b.tip_left);
  d3(a.tip_right, b.tip_right);
  const motion::BirdState &s = a.state, &t = b.state;
  d3(s.position, t.position);
  for (auto [x, y] : {std::pair{s.time, t.time},
                      {s.u, t.u},
                      {s.speed, t.speed},
                      {s.heading, t.heading},
                      {s.climb, t.climb},
                      {s.bank, t.bank},
                      {s.alpha, t.alpha},
                      {s.phase, t.phase},
                      {s.amplitude, t.amplitude},
                      {s.tail_pitch, t.tail_pitch},
                      {s.tail_spread, t.tail_spread},
                      {s.left_wing.arm1_flap, t.left_wing.arm1_flap},
                      {s.left_wing.arm2_flap, t.left_wing.arm2_flap},
                      {s.left_wing.arm1_sweep, t.left_wing.arm1_sweep},
                      {s.left_wing.arm2_sweep, t.left_wing.arm2_sweep}})
    d(x, y);
  if (s.mode != t.mode || s.from_mode != t.from_mode || s.style != t.style ||
      s.limited != t.limited)
    worst = INFINITY;
  return worst;
}

struct Tally {
  double worst = 0;
  long poses = 0, simd = 0, exact = 0;
  // SIMD lanes by what they read: a phase table, a power table, holds
  // (glide, bound, soar), a bound's arcs; and lanes of take-off or landing
  // flights (pose()'s).
  long phase_table = 0, power_table = 0, holds = 0, arcs = 0, ends = 0;
  long nested = 0;  // SIMD lanes blending from a blend (blended_joints' recursion)
  void add(const Tally& t) {
    worst = std::max(worst, t.worst);
    poses += t.poses, simd += t.simd, exact += t.exact;
    phase_table += t.phase_table, power_table += t.power_table, holds += t.holds;
    arcs += t.arcs, ends += t.ends, nested += t.nested;
  }
};

void count(Tally& tally, const motion::Pose& expected, const motion::Pose& got,
           const motion::Flight& f, bool in_lanes) {
  const double diff = pose_difference(expected, got);
  tally.worst = std::max(tally.worst, diff);
  tally.exact += diff == 0;
  ++tally.poses;
  tally.ends += f.ends.active();
  if (!in_lanes) return;
  ++tally.simd;
  tally.phase_table += !f.phase_table.empty(), tally.power_table += !f.power_table.empty();
  tally.holds += !f.glides.empty(), tally.arcs += !f.arcs.empty();
  double alpha = 1;
  const int e = motion::event_at(f, expected.state.time * f.hot.timeline_scale, alpha);
  tally.nested += e > 1 && alpha < 1 && f.events[e].source_alpha < 1;
}

// One scene's flights: per frame, every bird at the frame's time and at its
// shutter steps (birds outer, steps inner, as World::update asks) through
// pose_batch; the same lanes backwards through one PoseBatch built for the
// whole clip; and every bird at the frame's time through its pose_all (as
// the bench asks).
Tally compare_flights(const std::vector<motion::Flight>& flights, const motion::Clip& clip,
                      double shutter) {
  const double open = shutter / clip.fps;
  constexpr int kSteps = 5;
  Tally tally;
  const motion::PoseBatch batch_set(flights);
  std::vector<const motion::Flight*> lane_flights;
  std::vector<std::uint32_t> lane_birds;
  std::vector<double> lane_times;
  std::vector<motion::Pose> batch, all(flights.size());
  for (int frame = 1; frame <= clip.frame_count; ++frame) {
    const double t = clip.time_of_frame(frame);
    lane_flights.clear();
    lane_birds.clear();
    lane_times.clear();
    for (size_t b = 0; b < flights.size(); ++b)
      for (int s = -1; s < kSteps; ++s) {
        lane_flights.push_back(&flights[b]);
        lane_birds.push_back(static_cast<std::uint32_t>(b));
        lane_times.push_back(s < 0 ? t : t - open / 2 + open * s / (kSteps - 1));
      }
    batch.assign(lane_flights.size(), motion::Pose{});
    motion::pose_batch(lane_flights, lane_times, batch);
    for (size_t i = 0; i < batch.size(); ++i)
      count(tally, motion::pose(*lane_flights[i], lane_times[i]), batch[i], *lane_flights[i],
            batch_set.in_lanes(lane_birds[i], lane_times[i]));
    std::reverse(lane_birds.begin(), lane_birds.end());
    std::reverse(lane_times.begin(), lane_times.end());
    batch.assign(lane_birds.size(), motion::Pose{});
    batch_set.pose(lane_birds, lane_times, batch);
    for (size_t i = 0; i < batch.size(); ++i) {
      const motion::Flight& f = flights[lane_birds[i]];
      count(tally, motion::pose(f, lane_times[i]), batch[i], f,
            batch_set.in_lanes(lane_birds[i], lane_times[i]));
    }
    batch_set.pose_all(t, all);
    for (size_t b = 0; b < flights.size(); ++b)
      count(tally, motion::pose(flights[b], t), all[b], flights[b], batch_set.in_lanes(b, t));
  }
  return tally;
}

Tally compare_scene(const scene::SceneDesc& sc) {
  std::vector<motion::Flight> flights;
  for (const motion::FlightDesc& b : sc.birds) flights.push_back(motion::plan(b, sc.clip));
  return compare_flights(flights, sc.clip, sc.render.shutter);
}

Tally compare_scene(const std::string& path) {
  return compare_scene(scene::load_scene(path));
}

std::vector<std::string> scenes_to_compare() {
  std::vector<std::string> paths;
  for (const char* dir : {"scenes", "tests/flock_scenes"})
    for (const auto& e : std::filesystem::directory_iterator(source_path(dir)))
      // The 100 000-bird murmuration takes minutes to plan; its birds are
      // flock birds like flock_1000's.
      if (e.path().extension() == ".toml" && e.path().stem() != "murmuration")
        paths.push_back(e.path().string());
  std::sort(paths.begin(), paths.end());
  return paths;
}

// Every scene on one target; `all_scenes` false leaves out flock_1000 (the
// 200- and 250-bird flock scenes hold the same kind of birds).
void compare_on_target(std::int64_t target, bool all_scenes) {
  hwy::SetSupportedTargetsForTest(target);
  SCOPED_TRACE(motion::pose_batch_target());
  EXPECT_STREQ(motion::pose_batch_target(), hwy::TargetName(target));
  Tally all;
  for (const std::string& path : scenes_to_compare()) {
    if (!all_scenes && path.ends_with("flock_1000.toml")) continue;
    const Tally t = compare_scene(path);
    SCOPED_TRACE(path);
    EXPECT_LE(t.worst, kTolerance) << t.poses << " poses";
    std::printf(
        "%-6s %-28s %7ld poses, %5.1f %% in SIMD lanes, %5.1f %% bit-identical, worst %.3g\n",
        motion::pose_batch_target(), std::filesystem::path(path).filename().c_str(), t.poses,
        100.0 * double(t.simd) / double(t.poses), 100.0 * double(t.exact) / double(t.poses),
        t.worst);
    all.add(t);
  }
  hwy::SetSupportedTargetsForTest(0);
  EXPECT_LE(all.worst, kTolerance);
  // The comparison is of the SIMD path, not of pose() with itself: most of
  // the scenes' poses (the flocks' natural flapping, blends and holds) run
  // in its lanes.
  EXPECT_GT(double(all.simd) / double(all.poses), 0.8);
  // Blends from blends too (a fifth of flock_1000's blending lanes).
  std::printf("%s: %ld SIMD lanes blend from a blend\n", hwy::TargetName(target), all.nested);
  EXPECT_GT(all.nested, 0);
}

}  // namespace

TEST(PoseBatch, EqualsScalarPoseForEveryBirdOfEveryScene) {
  const std::int64_t best =
      hwy::SupportedTargets() & (HWY_AVX3 | HWY_AVX2 | HWY_SSE4 | HWY_STATIC_TARGET);
  compare_on_target(best & -best, true);
}

TEST(PoseBatch, EqualsScalarPoseOnEveryTarget) {
  for (std::int64_t target : {HWY_AVX3, HWY_AVX2, HWY_SSE4, HWY_STATIC_TARGET})
    if (hwy::SupportedTargets() & target) compare_on_target(target, false);
}

TEST(PoseBatch, AnyLengthAndOneFlightAtManyTimes) {
  const scene::SceneDesc sc = scene::load_scene(source_path("scenes/gull_flapglide.toml"));
  const motion::Flight f = motion::plan(sc.birds.at(0), sc.clip);
  // 0 to 19 lanes: every remainder of every SIMD width, all one flight.
  for (size_t n = 0; n < 20; ++n) {
    std::vector<const motion::Flight*> flights(n, &f);
    std::vector<double> times(n);
    for (size_t i = 0; i < n; ++i) times[i] = 0.37 * static_cast<double>(i);
    std::vector<motion::Pose> out(n);
    motion::pose_batch(flights, times, out);
    for (size_t i = 0; i < n; ++i)
      EXPECT_LE(pose_difference(motion::pose(f, times[i]), out[i]), kTolerance) << n << " " << i;
  }
}

// Flocks of each intermittent style (bouts, folds and arcs, soaring holds,
// beats following the power required, so phase and power tables), and a
// flock that takes off and lands (its ends are pose()'s, the flight between
// them not): every lane as pose() gives it.
TEST(PoseBatch, EqualsScalarPoseInFlocksOfEveryStyleAndWithEnds) {
  Tally all;
  for (const char* flock : {R"(species = "gull"
flight_style = "flap-glide")",
                            R"(species = "sparrow"
flight_style = "bound")",
                            R"(species = "albatross"
flight_style = "soar")",
                            R"(species = {pigeon = 0.5, gull = 0.5}
takeoff = true
landing = true)"}) {
    const std::string text = std::string(R"([clip]
fps = 30
duration = 6.0
[flock]
count = 16
route = [[0, 4, 0], [12, 9, 0], [24, 7, -8], [36, 5, -16]]
spread = [20, 4, 20]
seed = 5
)") + flock + "\n";
    const Tally t = compare_scene(scene::parse_scene(text, "styles.toml"));
    SCOPED_TRACE(text);
    EXPECT_LE(t.worst, kTolerance) << t.poses << " poses";
    std::printf("%7ld poses, %5.1f %% in SIMD lanes, worst %.3g\n", t.poses,
                100.0 * double(t.simd) / double(t.poses), t.worst);
    all.add(t);
  }
  // Each new path ran in the lanes, not only in pose().
  EXPECT_GT(all.holds, 0);
  EXPECT_GT(all.arcs, 0);
  EXPECT_GT(all.phase_table, 0);
  EXPECT_GT(all.power_table, 0);
  EXPECT_GT(all.ends, 0);
  std::printf("lanes with holds %ld, arcs %ld, phase table %ld, power table %ld; ends %ld\n",
              all.holds, all.arcs, all.phase_table, all.power_table, all.ends);
}
