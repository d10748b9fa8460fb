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
#include <memory>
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

// Rays at random times against a fast-turning bird; bird_primitives_from
// picks how its parts go into the BVH (embree_world_impl.h).
static void expect_fast_turning_parts_hit(std::size_t bird_primitives_from) {
  const geometry::BirdModel model = geometry::build_bird(*motion::find_species("gull"));
  render::WorldDesc desc;
  desc.birds = {&model};
  desc.time_steps = kSteps;
  desc.threads = 1;
  desc.bird_primitives_from = bird_primitives_from;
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
                                              mesh.positions[tri.z] - mesh.positions[tri.x])) /
                       2;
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

TEST(WorldMotion, FastTurningPartsAreHitAtEveryTimeInsideTheShutter) {
  expect_fast_turning_parts_hit(1000000);  // each part a primitive
}

// The same with the bird as one primitive (a large flock's way): its
// intersector tests the parts' boxes itself.
TEST(WorldMotion, FastTurningPartsOfABirdPrimitiveAreHitAtEveryTimeInsideTheShutter) {
  expect_fast_turning_parts_hit(1);
}

// A flock whose birds are one primitive each finds, for every ray, the hit
// the same flock with its parts in the BVH finds: the same bird, part,
// triangle and distance, and the same shadow-ray answers. The birds are
// packed closely (parts of neighbours overlap) and their parts spin
// between steps, so boxes overlap and a nearer part often lies behind a
// farther one's box.
TEST(WorldMotion, BirdPrimitivesHitWhatPartPrimitivesHit) {
  const geometry::BirdModel model = geometry::build_bird(*motion::find_species("pigeon"));
  constexpr int kBirds = 60;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<std::array<render::PartSteps, motion::kPartCount>> poses(kBirds);
  for (auto& bird : poses) {
    const glm::dvec3 at(unit(rng) * 1.5, unit(rng) * 1.5, unit(rng) * 1.5);
    for (render::PartSteps& steps : bird) {
      const glm::dvec3 axis = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)) - 0.5);
      for (int s = 0; s < kSteps; ++s)
        steps.push_back({glm::angleAxis(0.8 * s + 6 * unit(rng), axis),
                         at + glm::dvec3(0.05 * s, 0.02 * unit(rng), 0)});
    }
  }
  auto world_with = [&](std::size_t from) {
    render::WorldDesc desc;
    desc.birds.assign(kBirds, &model);
    desc.time_steps = kSteps;
    desc.threads = 1;
    desc.bird_primitives_from = from;
    auto w = std::make_unique<render::World>(desc);
    w->update(poses);
    return w;
  };
  const auto parts = world_with(1000000), birds = world_with(kBirds);
  std::vector<render::Ray> rays(20000);
  for (render::Ray& r : rays) {
    r.org = glm::vec3(unit(rng) * 8 - 3, unit(rng) * 8 - 3, -4);
    const glm::vec3 target(unit(rng) * 1.8, unit(rng) * 1.8, unit(rng) * 1.8);
    r.dir = glm::normalize(target - r.org);
    r.time = static_cast<float>(unit(rng));
  }
  std::vector<render::SurfaceHit> a(rays.size()), b(rays.size());
  parts->intersect_many(rays.data(), static_cast<int>(rays.size()), a.data());
  birds->intersect_many(rays.data(), static_cast<int>(rays.size()), b.data());
  int hits = 0, differ = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    hits += a[i].kind == render::SurfaceHit::Kind::Bird;
    differ += a[i].kind != b[i].kind || a[i].bird != b[i].bird || a[i].part != b[i].part ||
              a[i].t != b[i].t || a[i].normal != b[i].normal;
  }
  std::vector<render::Ray> shadows = rays;
  for (size_t i = 0; i < rays.size(); ++i) shadows[i].tfar = a[i].t * 0.999f + 0.5f;
  std::vector<unsigned char> sa(rays.size()), sb(rays.size());
  parts->occluded_many(shadows.data(), shadows.size(), sa.data());
  birds->occluded_many(shadows.data(), shadows.size(), sb.data());
  int blocked = 0, shadow_differ = 0;
  for (size_t i = 0; i < rays.size(); ++i) blocked += sa[i], shadow_differ += sa[i] != sb[i];
  EXPECT_GT(hits, 5000);
  EXPECT_EQ(differ, 0) << "of " << hits << " hits";
  EXPECT_GT(blocked, 5000);
  EXPECT_EQ(shadow_differ, 0) << "of " << blocked << " blocked shadow rays";
}
