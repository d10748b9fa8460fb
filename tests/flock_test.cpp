// The flock module on its own: the neighbour grid against brute force,
// placement keeps its spacing, and a simulated V keeps its birds apart.
#include "flock/flock.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <vector>

#include "flock/neighbour_grid.h"
#include "flock/placement.h"

using namespace wingbeat::flock;

namespace {

double hash01(std::uint64_t a, std::uint64_t b) {
  std::uint64_t x = a * 0x9e3779b97f4a7c15ULL ^ (b + 0x632be59bd9b4e019ULL);
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return static_cast<double>((x ^ (x >> 31)) >> 11) * 0x1p-53;
}

TEST(NeighbourGrid, KNearestMatchesBruteForce) {
  std::vector<glm::dvec3> p;
  for (std::uint64_t i = 0; i < 2000; ++i)
    p.push_back({40 * hash01(i, 0) - 20, 6 * hash01(i, 1), 40 * hash01(i, 2) - 20});
  const NeighbourGrid grid(p, 1.5);
  std::vector<Neighbour> got;
  for (std::uint32_t i = 0; i < p.size(); i += 7) {
    grid.k_nearest(i, 7, got);
    std::vector<Neighbour> all;
    for (std::uint32_t j = 0; j < p.size(); ++j)
      if (j != i) {
        const glm::dvec3 d = p[j] - p[i];
        all.push_back({glm::dot(d, d), j});
      }
    std::sort(all.begin(), all.end(), [](const Neighbour& a, const Neighbour& b) {
      return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && a.index < b.index);
    });
    ASSERT_EQ(got.size(), 7u);
    for (std::size_t k = 0; k < 7; ++k) EXPECT_EQ(got[k].index, all[k].index) << "bird " << i;
  }
}

TEST(Placement, EveryPairKeepsTheMeanOfItsSpacings) {
  std::vector<double> spacing;
  for (std::uint64_t i = 0; i < 200; ++i) spacing.push_back(i % 3 == 0 ? 3.0 : 1.0);
  std::vector<glm::dvec3> offsets;
  const auto failure = place_in_spread(
      spacing, {12, 3, 12}, [](std::uint64_t b, std::uint64_t c) { return hash01(b, c); }, offsets);
  ASSERT_FALSE(failure.has_value());
  double least = 1e300;
  for (std::size_t i = 0; i < offsets.size(); ++i)
    for (std::size_t j = i + 1; j < offsets.size(); ++j)
      least =
          std::min(least, glm::length(offsets[i] - offsets[j]) / (0.5 * (spacing[i] + spacing[j])));
  EXPECT_GE(least, 1.0);
  // Far too many for the box: a failure naming the first bird without a place.
  std::vector<double> crowd(5000, 3.0);
  const auto full = place_in_spread(
      crowd, {12, 3, 12}, [](std::uint64_t b, std::uint64_t c) { return hash01(b, c); }, offsets);
  ASSERT_TRUE(full.has_value());
  EXPECT_GT(full->needed_m3, full->available_m3);
  EXPECT_LT(full->bird, 5000u);
}

TEST(Simulate, AVOfGullsTurningKeepsItsSpacingAndItsSpeed) {
  const auto base = wingbeat::motion::Route::from_control_points(
      {{0, 10, 0}, {20, 10, 0}, {30, 10, 10}, {30, 10, 30}});
  FlockParams params;
  params.duration_s = 3;
  const double keep = kept_spacing(params, 1.4, 1.4);
  std::vector<FlockBird> birds(15);
  const auto places = place_in_v(birds.size(), keep, 0.5 * keep);
  for (std::size_t i = 0; i < birds.size(); ++i) {
    birds[i].span_m = 1.4;
    birds[i].speed_mps = 12;
    birds[i].max_turn_rad_s = 9.81 * std::tan(50 * 3.14159265358979 / 180) / 12;
    birds[i].place = places[i];
  }
  const FlockRoutes r = simulate(base, birds, params);
  ASSERT_EQ(r.control_points.size(), birds.size());
  // Nodes every quarter second: 12 segments, 37 control points each.
  for (const auto& c : r.control_points) ASSERT_EQ(c.size(), 37u);
  for (std::size_t k = 0; k < 37; k += 3) {
    double least = 1e300;
    for (std::size_t i = 0; i < birds.size(); ++i)
      for (std::size_t j = i + 1; j < birds.size(); ++j)
        least = std::min(least, glm::length(r.control_points[i][k] - r.control_points[j][k]));
    EXPECT_GE(least, 1.4) << "node " << k / 3;
  }
  // Constant speed: each route is as long as 12 m/s for the simulated time.
  for (double v : r.speed_mps) EXPECT_NEAR(v, 12, 0.12);
}

// 200 gulls of ±5 % speed in a cloud around a route that runs straight
// and then turns 90° left: the faster ones work their way forward through
// the flock, the turn reaches the front first.
FlockRoutes cloud_of_gulls(double alignment) {
  const auto base = wingbeat::motion::Route::through_waypoints(
      {{0, 10, 0}, {25, 10, 0}, {40, 10, 0}, {51, 10, 0}, {60, 10, 9}, {60, 10, 25}, {60, 10, 45}});
  FlockParams params;
  params.duration_s = 6;
  params.alignment = alignment;
  std::vector<FlockBird> birds(200);
  std::vector<double> spacing(birds.size(), kept_spacing(params, 1.4, 1.4));
  std::vector<glm::dvec3> offsets;
  EXPECT_FALSE(place_in_spread(
                   spacing, {12, 2, 8},
                   [](std::uint64_t b, std::uint64_t c) { return hash01(b, c + 100); }, offsets)
                   .has_value());
  for (std::size_t i = 0; i < birds.size(); ++i) {
    birds[i].span_m = 1.4;
    birds[i].speed_mps = 12 * (1 + 0.05 * (2 * hash01(i, 7) - 1));
    birds[i].max_turn_rad_s = 9.81 * std::tan(50 * 3.14159265358979 / 180) / birds[i].speed_mps;
    // The spread is in the route's frame at its start (+X): left is −Z.
    birds[i].place = {-offsets[i].z, offsets[i].y, offsets[i].x};
  }
  return simulate(base, birds, params);
}

// How much a bird's heading differs from its 7 nearest flock-mates' mean
// heading: the RMS angle over birds and route nodes (headings from the
// route's tangents, which the natural model flies).
double local_disorder(const FlockRoutes& r) {
  const std::size_t n = r.control_points.size(), nodes = (r.control_points[0].size() - 1) / 3;
  double sum = 0;
  int count = 0;
  for (std::size_t k = 0; k < nodes; ++k) {
    std::vector<glm::dvec3> p(n), h(n);
    for (std::size_t i = 0; i < n; ++i) {
      p[i] = r.control_points[i][3 * k];
      h[i] = glm::normalize(r.control_points[i][3 * k + 1] - p[i]);
    }
    const NeighbourGrid grid(p, 4.0);
    std::vector<Neighbour> nb;
    for (std::uint32_t i = 0; i < n; ++i) {
      grid.k_nearest(i, 7, nb);
      glm::dvec3 mean(0);
      for (const Neighbour& m : nb) mean += h[m.index];
      const double c = std::clamp(glm::dot(h[i], glm::normalize(mean)), -1.0, 1.0);
      sum += std::acos(c) * std::acos(c);
      ++count;
    }
  }
  return std::sqrt(sum / count) * 180 / 3.14159265358979;
}

TEST(Simulate, AlignmentMakesNeighboursFlyTheSameWay) {
  const double with = local_disorder(cloud_of_gulls(3.0));
  const double without = local_disorder(cloud_of_gulls(0.0));
  std::printf("heading off the 7 nearest mates' mean: %.2f° with alignment, %.2f° without\n", with,
              without);
  // Alignment is what keeps mates within 3° of each other here: without it
  // the same flock is at 4.2° (measured), so this check fails with it off.
  EXPECT_LT(with, 3.0);
  EXPECT_GT(without, 3.0);
}

}  // namespace
