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

}  // namespace
