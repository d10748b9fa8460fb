// [camera]: fixed, following a bird, or orbiting.
#include <array>
#include <cstdint>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <utility>

#include "scene/parse_parts.h"

namespace wingbeat::scene::detail {
namespace {

using Mode = CameraDesc::Mode;

constexpr std::array<std::string_view, 13> kCameraKeys = {
    "mode",      "position", "look_at", "up",     "fov",   "bird", "offset",
    "smoothing", "center",   "radius",  "height", "turns", "start"};

constexpr std::array<std::pair<std::string_view, Mode>, 3> kModes = {
    {{"fixed", Mode::Fixed}, {"follow", Mode::Follow}, {"orbit", Mode::Orbit}}};

// The keys only one mode reads; in another mode they would be ignored
// silently, which hides mistakes such as a forgotten `mode = "orbit"`.
struct ModeKeys {
  Mode mode;
  std::string_view name;
  std::array<std::string_view, 5> keys;
};
constexpr std::array<ModeKeys, 3> kModeKeys = {{
    {Mode::Fixed, "fixed", {"position", "look_at", "", "", ""}},
    {Mode::Follow, "follow", {"bird", "offset", "smoothing", "", ""}},
    {Mode::Orbit, "orbit", {"center", "radius", "height", "turns", "start"}},
}};

const Range kCoordinate = Range::closed(-kMaxCoordinate, kMaxCoordinate);

// The middle of what the birds occupy: route control points, and where a
// bird flapping in place stands (it has no route; without it a turntable
// would circle the origin and show only the shadow).
glm::dvec3 birds_centre(const SceneDesc& scene) {
  glm::dvec3 lo(HUGE_VAL), hi(-HUGE_VAL);
  const auto add = [&](const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  };
  for (const auto& bird : scene.birds) {
    if (bird.in_place) add(bird.position);
    for (const auto& p : bird.route_points) add(p);
  }
  return lo.x <= hi.x ? (lo + hi) * 0.5 : glm::dvec3(0);
}

}  // namespace

void parse_camera(const std::string& file, const toml::node* node, SceneDesc& scene) {
  CameraDesc& camera = scene.camera;
  if (!node) {
    // No [camera]: ride with the first bird at the span-scaled offset, the
    // one default that shows a sparrow and an albatross alike.
    camera.mode = Mode::Follow;
    camera.follow_bird = 0;
    return;
  }
  const TableReader t(file, expect_table(file, *node, "camera"), "camera", kCameraKeys);
  camera.pos = t.has("mode") ? t.pos("mode") : t.pos();
  camera.mode = t.choice<Mode>("mode", kModes).value_or(Mode::Fixed);
  for (const auto& m : kModeKeys) {
    if (m.mode == camera.mode) continue;
    for (const auto key : m.keys) {
      if (!key.empty()) {
        t.reject(key, "only used when camera.mode = \"" + std::string(m.name) + "\"");
      }
    }
  }

  camera.fov_rad = t.angle_deg("fov", Range::open(0, 180)).value_or(camera.fov_rad);
  if (const auto up = t.vec3("up", kCoordinate)) {
    if (glm::length(*up) == 0) t.fail("up", "must not be [0, 0, 0]");
    camera.up = glm::normalize(*up);
  }

  switch (camera.mode) {
    case Mode::Fixed: {
      const auto position = t.vec3("position", kCoordinate);
      const auto look_at = t.vec3("look_at", kCoordinate);
      if (position.has_value() != look_at.has_value()) {
        t.fail(position ? "position" : "look_at",
               "give both camera.position and camera.look_at, or neither (the renderer then "
               "frames the routes)");
      }
      if (!position) {
        camera.auto_frame = true;
        break;
      }
      if (*position == *look_at) t.fail("look_at", "must differ from camera.position");
      const glm::dvec3 view = glm::normalize(*look_at - *position);
      if (glm::length(glm::cross(view, camera.up)) < 1e-9) {
        t.fail(t.has("up") ? "up" : "look_at",
               "the view direction is parallel to camera.up; the camera's roll is undefined");
      }
      camera.position = *position;
      camera.look_at = *look_at;
      break;
    }
    case Mode::Follow: {
      const auto bird = t.integer("bird", 0, INT64_MAX).value_or(0);
      if (static_cast<std::uint64_t>(bird) >= scene.birds.size()) {
        t.fail("bird", "no bird " + std::to_string(bird) + "; the scene has " +
                           std::to_string(scene.birds.size()) + " (0 to " +
                           std::to_string(scene.birds.size() - 1) + ")");
      }
      camera.follow_bird = static_cast<int>(bird);
      camera.follow_offset = t.vec3("offset", Range::closed(-1e4, 1e4));
      camera.follow_smoothing_s =
          t.number("smoothing", Range::closed(0, 3600)).value_or(camera.follow_smoothing_s);
      break;
    }
    case Mode::Orbit: {
      if (!t.has("radius")) t.fail_table("mode \"orbit\" needs 'radius' (metres)");
      camera.orbit_center = t.vec3("center", kCoordinate).value_or(birds_centre(scene));
      camera.orbit_radius = *t.number("radius", Range::above_to(0, kMaxCoordinate));
      camera.orbit_height = t.number("height", kCoordinate).value_or(0);
      camera.orbit_turns = t.number("turns", Range::closed(-1000, 1000)).value_or(1);
      camera.orbit_start_rad = t.angle_deg("start").value_or(0);
      break;
    }
  }
}

}  // namespace wingbeat::scene::detail
