// The world's motion-blurred bird parts against brute force: a part's box
// over the shutter must hold every place the part passes through between
// time steps, or rays at in-between times miss a wing that is there. Each
// ray's expected hit comes from transforming the ray into the part's frame at
// the ray's time (slerp of the step rotations, linear translation — how
// Embree interpolates an instance and how the world's parts are traced) and
// testing every triangle of the mesh.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <random>
#include <vector>

#include "geometry/bird_mesh.h"
#include "motion/species.h"
#include "render/world.h"

using namespace wingbeat;

namespace {

constexpr int kSteps = 3;

// Möller–Trumbore; the nearest t in (0, tfar) or -1.
float nearest_triangle(const geometry::Mesh& m, const glm::vec3& o, const glm::vec3& d) {
  float best = -1;
  for (const glm::uvec3& tri : m.triangles) {
    const glm::vec3 a = m.positions[tri.x], e1 = m.positions[tri.y] - a,
                    e2 = m.positions[tri.z] - a;
    const glm::vec3 p = glm::cross(d, e2);
    const float det = glm::dot(e1, p);
    if (std::abs(det) < 1e-12f) continue;
    const float inv = 1 / det;
    const glm::vec3 s = o - a;
    const float u = glm::dot(s, p) * inv;
    if (u < 0 || u > 1) continue;
    const glm::vec3 q = glm::cross(s, e1);
    const float v = glm::dot(d, q) * inv;
    if (v < 0 || u + v > 1) continue;
    const float t = glm::dot(e2, q) * inv;
    if (t > 0 && (best < 0 || t < best)) best = t;
  }
  return best;
}

}  // namespace

TEST(WorldMotion, FastTurningPartsAreHitAtEveryTimeInsideTheShutter) {
  const geometry::BirdModel model = geometry::build_bird(*motion::find_species("gull"));
  render::WorldDesc desc;
  desc.birds = {&model};
  desc.time_steps = kSteps;
  desc.threads = 1;
  render::World world(desc);

  // Every part turns 150° about a tilted axis per time segment (far beyond
  // any wing beat) and moves 0.6 m, so the arcs bulge well out of the step
  // boxes' hull; all parts share the bird's origin, as an exploded bird.
  const glm::dvec3 axis = glm::normalize(glm::dvec3(0.3, 1, 0.2));
  std::vector<std::array<render::PartSteps, motion::kPartCount>> poses(1);
  std::vector<glm::dquat> rot(kSteps);
  std::vector<glm::dvec3> shift(kSteps);
  for (int s = 0; s < kSteps; ++s) {
    rot[s] = glm::angleAxis(glm::radians(150.0) * s, axis);
    shift[s] = {0.6 * s, 2, 0};
  }
  for (int part = 0; part < motion::kPartCount; ++part)
    for (int s = 0; s < kSteps; ++s) poses[0][part].push_back({rot[s], shift[s]});
  world.update(poses);

  const int part = static_cast<int>(motion::Part::LeftArm2);  // the outermost, widest sweep
  const geometry::Mesh& mesh = model.parts[part];
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0, 1);
  int expected_hits = 0, found = 0, missed = 0;
  for (int k = 0; k < 4000; ++k) {
    const float time = unit(rng);
    // The part's transform at `time`, as the world interpolates it.
    const float x = time * (kSteps - 1);
    const int seg = std::min(static_cast<int>(x), kSteps - 2);
    const float f = x - static_cast<float>(seg);
    const glm::quat q = glm::slerp(glm::quat(rot[seg]), glm::quat(rot[seg + 1]), f);
    const glm::vec3 t = glm::mix(glm::vec3(shift[seg]), glm::vec3(shift[seg + 1]), f);
    // Aim at the hand wing from a random direction 5 m away: at
    // the middle of a random triangle (not an edge, where two tracers may
    // honestly disagree), where it is at that time,
    const glm::uvec3 tri =
        mesh.triangles[static_cast<size_t>(unit(rng) * float(mesh.triangles.size() - 1))];
    // A sliver (the hand's tip closes to a point: 4e-8 m² there) is all
    // edge: its middle is no interior either tracer must find.
    const float area = glm::length(glm::cross(mesh.positions[tri.y] - mesh.positions[tri.x],
                                              mesh.positions[tri.z] - mesh.positions[tri.x])) / 2;
    if (area < 1e-6f) continue;
    const glm::vec3 centre =
        (mesh.positions[tri.x] + mesh.positions[tri.y] + mesh.positions[tri.z]) / 3.0f;
    const glm::vec3 target = q * centre + t;
    const glm::vec3 dir =
        glm::normalize(glm::vec3(unit(rng) - 0.5f, unit(rng) - 0.5f, unit(rng) - 0.5f));
    render::Ray ray;
    ray.org = target - 5.0f * dir;
    ray.dir = dir;
    ray.time = time;
    // Expected: the nearest triangle of this part, in the part's frame.
    const glm::quat inv = glm::conjugate(q);
    const float te = nearest_triangle(mesh, inv * (ray.org - t), inv * dir);
    if (te < 0) continue;
    ++expected_hits;
    render::SurfaceHit hit;
    // Another part may lie in front (all share the origin): any hit no
    // farther than the expected one counts.
    if (world.intersect(ray, hit) && hit.t <= te + 1e-3f)
      ++found;
    else
      ++missed;
  }
  EXPECT_GT(expected_hits, 1000);
  EXPECT_EQ(missed, 0) << found << " of " << expected_hits << " rays found the part";
}
