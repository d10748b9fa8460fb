// The route's arc-length inverse (src/motion/route.*): the table's u(s)
// against the searched inverse it is built from, on every scene's routes,
// and how often a flock's poses read the table rather than search.
#include "motion/route.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "test_support.h"

namespace {

using wingbeat::motion::Route;

// Every route a scene's birds fly (in-place birds have none).
std::vector<Route> routes_of(const std::string& scene) {
  const wingbeat::scene::SceneDesc sc = wingbeat::scene::load_scene(scene);
  std::vector<Route> routes;
  for (const auto& d : sc.birds)
    if (!d.in_place) routes.push_back(Route::make(d.route_kind, d.route_points, d.route_tables));
  return routes;
}

// The scenes in scenes/ but the 100 000-bird murmuration (its routes are
// simulated as flock_1000's are, with the same tables).
std::vector<std::string> scene_files() {
  std::vector<std::string> files;
  for (const auto& e :
       std::filesystem::directory_iterator(wingbeat::testing::source_path("scenes")))
    if (e.path().extension() == ".toml" && e.path().stem() != "murmuration")
      files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(RouteInverse, TableMatchesTheSearchedInverseOnEveryScenesRoutes) {
  // 1000 points a route besides the joins' neighbourhoods: the table's u(s)
  // within 1e-11 of the searched inverse everywhere (what build_inverse
  // promises, checking only 3 points a cell).
  double worst = 0;
  std::string where;
  std::size_t routes = 0;
  for (const std::string& file : scene_files()) {
    for (const Route& r : routes_of(file)) {
      ++routes;
      std::vector<double> at;
      for (int i = 0; i <= 1000; ++i) at.push_back(r.length() * (i + 0.37) / 1001.0);
      // Just either side of every segment join, where the curvature jumps.
      for (int j = 1; j < r.segment_count(); ++j) {
        const double s = r.distance_at(double(j) / r.segment_count());
        for (double d : {-1e-3, -1e-6, 0.0, 1e-6, 1e-3}) at.push_back(s + d);
      }
      for (double s : at) {
        const double err = std::abs(r.u_at_distance(s) - r.u_at_distance_searched(s));
        if (err > worst) worst = err, where = file;
      }
    }
  }
  EXPECT_GT(routes, 1000u);
  EXPECT_LE(worst, 1e-11) << where;
  std::printf("worst |u(s) - searched| over %zu routes: %.3g (%s)\n", routes, worst, where.c_str());
}

TEST(RouteInverse, AFlocksPosesReadTheTableNotTheSearch) {
  // flock_1000's simulated routes (13 segments, 4 cells each), at 48 times
  // a second along each bird's route: every one on the table's polynomial
  // (with the joins' cells left out, a third of them searched).
  const std::vector<Route> routes =
      routes_of(wingbeat::testing::source_path("scenes/flock_1000.toml"));
  std::size_t fast = 0, all = 0;
  for (const Route& r : routes) {
    for (int i = 0; i < 48 * 5; ++i) {
      const double s = r.length() * (i + 0.5) / (48 * 5);
      ++all;
      fast += r.on_fast_path(s) ? 1 : 0;
    }
  }
  const double share = double(fast) / double(all);
  std::printf("on the fast path: %zu of %zu (%.4f)\n", fast, all, share);
  EXPECT_GE(share, 0.999);
}

TEST(RouteInverse, ASplitCellFollowsTheCurvatureJumpAtAJoin) {
  // Two segments, straight then a tight curve: one cell across the join
  // (8 cells a segment of unequal length), each side its own piece.
  const Route r = Route::from_control_points(
      {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {0, 0, 3}, {0, 0, 4}, {1, 0, 5}, {2, 0, 4}}, {256, 8});
  const double join = r.distance_at(0.5);
  std::size_t fast = 0;
  double worst = 0;
  for (int i = -200; i <= 200; ++i) {
    const double s = join + i * 1e-3;
    fast += r.on_fast_path(s) ? 1 : 0;
    worst = std::max(worst, std::abs(r.u_at_distance(s) - r.u_at_distance_searched(s)));
  }
  EXPECT_EQ(fast, 401u);
  EXPECT_LE(worst, 1e-11);
}

}  // namespace
