// Routes as the file writes them: Bézier control points or waypoints.
#include <exception>

#include "motion/route.h"
#include "scene/parse_parts.h"

namespace wingbeat::scene::detail {
namespace {

std::string count_text(std::size_t n) {
  return std::to_string(n);
}

// Bézier chains share end points: 4, 7, 10, ... points (spec §4).
bool valid_bezier_count(std::size_t n) {
  return n >= 4 && (n - 1) % 3 == 0;
}

}  // namespace

RouteInput read_route(const TableReader& table) {
  const bool has_route = table.has("route"), has_waypoints = table.has("waypoints");
  if (has_route && has_waypoints) {
    // Point at whichever comes second in the file: that is the surprise.
    const SourcePos r = table.pos("route"), w = table.pos("waypoints");
    const bool route_later = r.line > w.line || (r.line == w.line && r.column > w.column);
    table.fail(route_later ? "route" : "waypoints",
               "give either 'route' (Bezier control points) or 'waypoints', not both");
  }
  if (!has_route && !has_waypoints) {
    table.fail_table(
        "needs a route: 'route' (Bezier control points) or 'waypoints' (a curve through them)");
  }
  RouteInput route;
  const std::string_view key = has_route ? "route" : "waypoints";
  route.kind = has_route ? motion::RouteKind::Bezier : motion::RouteKind::Waypoints;
  route.pos = table.pos(key);
  route.path = table.key_path(key);

  const toml::array* points = table.array(key);
  const std::size_t n = points->size();
  if (n > kMaxRoutePoints) {
    table.fail(key, "at most " + count_text(kMaxRoutePoints) + " points, got " + count_text(n));
  }
  if (has_route && !valid_bezier_count(n)) {
    table.fail(key, "needs 4 or 3n+1 points, got " + count_text(n));
  }
  if (!has_route && n < 2) {
    table.fail(key, "needs at least 2 waypoints, got " + count_text(n));
  }
  route.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    route.points.push_back(read_vec3(table.file(), *points->get(i), index_path(route.path, i),
                                     Range::closed(-kMaxCoordinate, kMaxCoordinate)));
  }

  bool all_equal = true;
  for (const auto& p : route.points) all_equal = all_equal && p == route.points.front();
  if (all_equal) table.fail(key, "all points are equal; a route needs some length");
  if (!has_route) {
    // A curve "through" the same point twice in a row has no direction there.
    for (std::size_t i = 1; i < n; ++i) {
      if (route.points[i] == route.points[i - 1]) {
        throw scene_error(table.file(), pos_of(*points->get(i)), index_path(route.path, i),
                          "repeats the waypoint before it");
      }
    }
  }
  return route;
}

double route_length(const std::string& file, const RouteInput& route) {
  double length = 0;
  try {
    length = motion::Route::make(route.kind, route.points).length();
  } catch (const std::exception& e) {
    throw scene_error(file, route.pos, route.path, e.what());
  }
  if (!(length > 0) || !std::isfinite(length)) {
    throw scene_error(file, route.pos, route.path,
                      "route length is " + format_number(length) + "; a route needs some length");
  }
  return length;
}

}  // namespace wingbeat::scene::detail
