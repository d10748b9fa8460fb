#include "render/motion_vectors.h"

#include <algorithm>
#include <glm/gtc/quaternion.hpp>

namespace wingbeat::render {

motion::RigidTransform transform_at(const PartSteps& steps, float time) {
  if (steps.size() < 2) return steps.front();
  const int segments = static_cast<int>(steps.size()) - 1;
  const double x = std::clamp(double(time), 0.0, 1.0) * segments;
  const int s = std::min(static_cast<int>(x), segments - 1);
  const double f = x - s;
  const motion::RigidTransform& a = steps[static_cast<size_t>(s)];
  const motion::RigidTransform& b = steps[static_cast<size_t>(s) + 1];
  glm::dquat q1 = b.rotation;
  if (glm::dot(a.rotation, q1) < 0) q1 = -q1;  // q and −q are one rotation
  motion::RigidTransform t;
  t.rotation = glm::normalize(glm::slerp(a.rotation, q1, f));
  t.translation = a.translation + (b.translation - a.translation) * f;
  return t;
}

namespace {

// The inverse of a rigid transform applied to p.
glm::dvec3 undo(const motion::RigidTransform& t, const glm::dvec3& p) {
  return glm::conjugate(t.rotation) * (p - t.translation);
}

// Screen displacement from `from` to `to` in pixels, v up; 0 where either
// point is behind its camera.
glm::dvec2 displacement(const Camera& cam_from, const glm::dvec3& from, const Camera& cam_to,
                        const glm::dvec3& to, int width, int height) {
  glm::dvec2 a, b;
  if (!cam_from.project(from, width, height, a) || !cam_to.project(to, width, height, b))
    return glm::dvec2(0);
  return {b.x - a.x, a.y - b.y};  // pixel rows run down; v runs up
}

}  // namespace

std::vector<float> motion_vectors(const CompositingFilm& film, const MotionFrames& f) {
  const std::vector<PixelSurface>& surfaces = film.surfaces();
  std::vector<float> out(4 * surfaces.size(), 0.0f);
  for (size_t i = 0; i < surfaces.size(); ++i) {
    const PixelSurface& s = surfaces[i];
    if (!s.hit) continue;
    const glm::dvec3 seen(s.position);
    glm::dvec3 now = seen, before = seen, after = seen;
    if (s.bird >= 0) {
      // The point in its part's frame, then carried to each frame's pose.
      const size_t b = static_cast<size_t>(s.bird), p = static_cast<size_t>(s.part);
      const glm::dvec3 local = undo(transform_at((*f.steps)[b][p], s.time), seen);
      now = f.now[b][p].apply(local);
      before = f.before[b][p].apply(local);
      after = f.after[b][p].apply(local);
    }
    const glm::dvec2 fwd =
        displacement(f.camera_now, now, f.camera_after, after, f.width, f.height);
    const glm::dvec2 bwd =
        displacement(f.camera_now, now, f.camera_before, before, f.width, f.height);
    out[4 * i + 0] = static_cast<float>(fwd.x);
    out[4 * i + 1] = static_cast<float>(fwd.y);
    out[4 * i + 2] = static_cast<float>(bwd.x);
    out[4 * i + 3] = static_cast<float>(bwd.y);
  }
  return out;
}

}  // namespace wingbeat::render
