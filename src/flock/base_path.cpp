#include "flock/base_path.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace wingbeat::flock {
namespace {

// Table entries per metre of path, at least kMinEntries in all: a linear
// frame between entries 5 cm apart is off the curve by far less than a body.
constexpr double kEntriesPerMetre = 20;
constexpr int kMinEntries = 256;
constexpr int kMaxEntries = 1 << 20;

PathFrame frame_of(const glm::dvec3& position, const glm::dvec3& derivative) {
  PathFrame f;
  f.position = position;
  const double speed = glm::length(derivative);
  if (speed > 1e-12) f.tangent = derivative / speed;
  glm::dvec3 n = glm::cross(glm::dvec3(0, 1, 0), f.tangent);
  // A vertical tangent has no horizontal normal: take world +X.
  f.normal = glm::length(n) > 1e-9 ? glm::normalize(n) : glm::dvec3(1, 0, 0);
  f.up = glm::cross(f.tangent, f.normal);
  return f;
}

}  // namespace

BasePath::BasePath(const motion::Route& route) : length_(route.length()) {
  const int n =
      std::clamp(static_cast<int>(std::ceil(length_ * kEntriesPerMetre)), kMinEntries, kMaxEntries);
  step_ = length_ / n;
  table_.reserve(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) {
    const double u = route.u_at_distance(i * step_);
    glm::dvec3 p, d;
    route.position_and_derivative(u, p, d);
    table_.push_back(frame_of(p, d));
  }
}

PathFrame BasePath::at(double s) const {
  if (s <= 0 || s >= length_) {
    PathFrame f = s <= 0 ? table_.front() : table_.back();
    f.position += f.tangent * (s <= 0 ? s : s - length_);
    return f;
  }
  const double x = s / step_;
  const auto i = std::min(static_cast<std::size_t>(x), table_.size() - 2);
  const double w = x - static_cast<double>(i);
  const PathFrame &a = table_[i], &b = table_[i + 1];
  PathFrame f;
  f.position = a.position + (b.position - a.position) * w;
  f.tangent = glm::normalize(a.tangent + (b.tangent - a.tangent) * w);
  f.normal = glm::normalize(a.normal + (b.normal - a.normal) * w);
  f.up = glm::cross(f.tangent, f.normal);
  return f;
}

void BasePath::position_and_tangent(double s, glm::dvec3& position, glm::dvec3& tangent) const {
  // at()'s arithmetic for these two, without the normal and up.
  if (s <= 0 || s >= length_) {
    const PathFrame& f = s <= 0 ? table_.front() : table_.back();
    position = f.position + f.tangent * (s <= 0 ? s : s - length_);
    tangent = f.tangent;
    return;
  }
  const double x = s / step_;
  const auto i = std::min(static_cast<std::size_t>(x), table_.size() - 2);
  const double w = x - static_cast<double>(i);
  const PathFrame &a = table_[i], &b = table_[i + 1];
  position = a.position + (b.position - a.position) * w;
  tangent = glm::normalize(a.tangent + (b.tangent - a.tangent) * w);
}

double BasePath::project(const glm::dvec3& p, double guess) const {
  // Two Newton steps on (P(s) − p)·T(s) = 0 with the path's unit speed: the
  // guess is last step's answer moved by the bird's own advance, so it is
  // already within a few centimetres.
  double s = guess;
  for (int k = 0; k < 2; ++k) {
    glm::dvec3 position, tangent;
    position_and_tangent(s, position, tangent);
    s += glm::dot(p - position, tangent);
  }
  return s;
}

}  // namespace wingbeat::flock
