// The flock module on its own: the neighbour grid against brute force, the
// neighbour lists against the grid,
// placement keeps its spacing, and a simulated V keeps its birds apart.
#include "flock/flock.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <vector>

#include "flock/neighbour_grid.h"
#include "flock/neighbour_lists.h"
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

// A lattice of birds flying as one (equal distances, so ties), birds flying
// through it at their own velocities (so lists go stale), and a few
// stragglers far out.
std::vector<glm::dvec3> lattice_and_fliers(std::vector<glm::dvec3>& velocity) {
  std::vector<glm::dvec3> p;
  velocity.clear();
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 4; ++y)
      for (int z = 0; z < 8; ++z) {
        p.push_back({x - 4.0, y, z - 4.0});
        velocity.push_back({0, 0, 10});
      }
  for (std::uint64_t i = 0; i < 3000; ++i) {
    p.push_back({30 * hash01(i, 0) - 15, 6 * hash01(i, 1) - 1, 30 * hash01(i, 2) - 15});
    velocity.push_back({3 * hash01(i, 3) - 1.5, hash01(i, 4) - 0.5, 10 + 3 * hash01(i, 5) - 1.5});
  }
  for (int i = 0; i < 5; ++i) {
    p.push_back({60.0 + 9 * i, 40, -50});
    velocity.push_back({0, -1, 2});
  }
  return p;
}

TEST(NeighbourLists, AnswerExactlyAsTheGridWhileBirdsMove) {
  std::vector<glm::dvec3> velocity;
  std::vector<glm::dvec3> p = lattice_and_fliers(velocity);
  const auto n = static_cast<std::uint32_t>(p.size());
  std::vector<std::uint32_t> key(n);  // a numbering of the caller's own
  for (std::uint32_t i = 0; i < n; ++i) key[i] = (i * 7919u) % n;
  std::vector<double> radius(n);
  for (std::uint32_t i = 0; i < n; ++i) radius[i] = i % 3 == 0 ? 1.6 : 1.2;
  constexpr int k = 7;
  constexpr double cell = 0.9;
  NeighbourLists lists(k, radius, 0.5, key);
  std::vector<std::vector<Neighbour>> nearest(n), close(n);
  std::vector<Neighbour> want_nearest, want_close;
  const auto within = [&](std::vector<Neighbour> c, std::uint32_t i) {
    std::erase_if(c, [&](const Neighbour& nb) { return nb.distance2 >= radius[i] * radius[i]; });
    std::sort(c.begin(), c.end(),
              [](const Neighbour& a, const Neighbour& b) { return a.index < b.index; });
    return c;
  };
  std::size_t differ = 0;
  for (int search = 0; search < 40; ++search) {
    lists.search(p, cell,
                 [&](std::uint32_t i, const std::vector<Neighbour>& nb, std::vector<Neighbour>& c) {
                   nearest[i] = nb;
                   close[i] = c;
                 });
    const NeighbourGrid grid(p, cell, key);
    for (std::uint32_t i = 0; i < n; ++i) {
      grid.k_nearest_and_close(i, k, 1.6, want_nearest, want_close);
      bool same = nearest[i].size() == want_nearest.size();
      for (std::size_t m = 0; same && m < want_nearest.size(); ++m)
        same = nearest[i][m].index == want_nearest[m].index &&
               nearest[i][m].distance2 == want_nearest[m].distance2;
      const auto got = within(close[i], i), want = within(want_close, i);
      same = same && got.size() == want.size();
      for (std::size_t m = 0; same && m < want.size(); ++m) same = got[m].index == want[m].index;
      differ += same ? 0 : 1;
    }
    for (std::uint32_t i = 0; i < n; ++i) p[i] += velocity[i] * 0.05;
  }
  EXPECT_EQ(differ, 0u);
  // The lists did the work, and were made again as they went stale.
  const NeighbourLists::Counts& c = lists.counts();
  std::printf("lists: %lld made, %lld answers from lists, %lld from the grid\n", c.rebuilds,
              c.from_lists, c.from_grid);
  EXPECT_GT(c.from_lists, 10 * c.from_grid);
  EXPECT_GE(c.rebuilds, 3);
  EXPECT_LE(c.rebuilds, 20);
}

TEST(NeighbourGrid, WithinFindsEveryBirdNearerThanTheReach) {
  std::vector<glm::dvec3> velocity;
  const std::vector<glm::dvec3> p = lattice_and_fliers(velocity);
  const NeighbourGrid grid(p, 0.8);
  std::vector<Neighbour> got;
  for (std::uint32_t i = 0; i < p.size(); i += 5) {
    const double reach = 1 + 0.5 * hash01(i, 9);
    ASSERT_TRUE(grid.within(i, reach, got));
    std::vector<std::uint32_t> found, want;
    for (const Neighbour& nb : got) found.push_back(nb.index);
    for (std::uint32_t j = 0; j < p.size(); ++j)
      if (j != i && glm::dot(p[j] - p[i], p[j] - p[i]) < reach * reach) want.push_back(j);
    std::sort(found.begin(), found.end());
    EXPECT_EQ(found, want) << "bird " << i;
  }
  // Farther than kMaxRings cells: no answer rather than a short one.
  EXPECT_FALSE(grid.within(0, grid.cell() * (NeighbourGrid::kMaxRings + 0.5), got));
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
