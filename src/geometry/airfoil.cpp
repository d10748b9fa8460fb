#include "geometry/airfoil.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

namespace wingbeat::geometry {

std::vector<float> chord_nodes(int count) {
  std::vector<float> xi(count);
  for (int i = 0; i < count; ++i) {
    const double u = static_cast<double>(i) / (count - 1);
    xi[i] = static_cast<float>(0.5 * (1 - std::cos(std::numbers::pi * u)));
  }
  xi.front() = 0;
  xi.back() = 1;
  return xi;
}

float thickness_shape(float xi) {
  // sqrt(ξ)(1−ξ)^1.5 peaks at ξ = 1/4 with value 0.5·0.75^1.5.
  constexpr float kPeak = 0.32476f;
  if (xi <= 0 || xi >= 1) return 0;
  return std::sqrt(xi) * std::pow(1 - xi, 1.5f) / kPeak;
}

SlabSection airfoil_section(const Airfoil& a, std::span<const float> nodes) {
  SlabSection s;
  s.up = glm::normalize(glm::cross(a.chord_dir, a.span_dir));
  s.span_dir = a.span_dir;
  // A trailing edge a hair thick rather than knife sharp: a cambered knife
  // edge has no outward direction for a smooth normal, a blunt one does.
  const float trailing = std::max(0.03f * a.half_thickness, a.min_trailing_edge);
  for (const float xi : nodes) {
    const float yc = a.camber * 4 * xi * (1 - xi);
    s.mid.push_back(a.origin + a.chord_dir * (a.le + (a.te - a.le) * xi) + s.up * yc);
    s.half.push_back(a.half_thickness * thickness_shape(xi) + trailing * xi);
    s.uv.push_back({a.eta, xi});
  }
  return s;
}

}  // namespace wingbeat::geometry
