// [sun], [sky], [ground]: what the birds fly in.
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "scene/parse_parts.h"
#include "util/angles.h"

namespace wingbeat::scene::detail {
namespace {

constexpr std::array<std::string_view, 5> kSunKeys = {"elevation", "azimuth", "angular_diameter",
                                                      "intensity", "color"};
constexpr std::array<std::string_view, 4> kSkyKeys = {"kind", "zenith", "horizon", "intensity"};
constexpr std::array<std::string_view, 5> kGroundKeys = {"kind", "height", "color", "color2",
                                                         "checker_size"};

constexpr std::array<std::pair<std::string_view, SkyDesc::Kind>, 2> kSkyKinds = {
    {{"gradient", SkyDesc::Kind::Gradient}, {"none", SkyDesc::Kind::None}}};
constexpr std::array<std::pair<std::string_view, GroundDesc::Kind>, 3> kGroundKinds = {
    {{"plain", GroundDesc::Kind::Plain},
     {"checker", GroundDesc::Kind::Checker},
     {"none", GroundDesc::Kind::None}}};

// Light is linear and unbounded above, but a huge value only saturates
// every pixel; the cap keeps products of them finite.
const Range kIntensity = Range::closed(0, 1e6);

}  // namespace

void parse_sun(const std::string& file, const toml::node* node, SunDesc& sun) {
  if (!node) return;
  const TableReader t(file, expect_table(file, *node, "sun"), "sun", kSunKeys);
  sun.elevation_rad = t.angle_deg("elevation", Range::closed(-90, 90)).value_or(sun.elevation_rad);
  const double azimuth = t.angle_deg("azimuth").value_or(sun.azimuth_rad);
  sun.azimuth_rad = util::wrap_turn(azimuth);
  sun.angular_diameter_rad =
      t.angle_deg("angular_diameter", Range::closed(0, 45)).value_or(sun.angular_diameter_rad);
  sun.intensity = t.number("intensity", kIntensity).value_or(sun.intensity);
  sun.color = t.color("color").value_or(sun.color);
}

void parse_sky(const std::string& file, const toml::node* node, SkyDesc& sky) {
  if (!node) return;
  const TableReader t(file, expect_table(file, *node, "sky"), "sky", kSkyKeys);
  sky.kind = t.choice<SkyDesc::Kind>("kind", kSkyKinds).value_or(sky.kind);
  sky.zenith = t.color("zenith").value_or(sky.zenith);
  sky.horizon = t.color("horizon").value_or(sky.horizon);
  sky.intensity = t.number("intensity", kIntensity).value_or(sky.intensity);
}

void parse_ground(const std::string& file, const toml::node* node, GroundDesc& ground) {
  if (!node) return;
  const TableReader t(file, expect_table(file, *node, "ground"), "ground", kGroundKeys);
  ground.kind = t.choice<GroundDesc::Kind>("kind", kGroundKinds).value_or(ground.kind);
  ground.height =
      t.number("height", Range::closed(-kMaxCoordinate, kMaxCoordinate)).value_or(ground.height);
  ground.color = t.color("color").value_or(ground.color);
  ground.color2 = t.color("color2").value_or(ground.color2);
  ground.checker_size =
      t.number("checker_size", Range::above_to(0, kMaxCoordinate)).value_or(ground.checker_size);
}

}  // namespace wingbeat::scene::detail
