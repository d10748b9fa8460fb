// The bird parts as one Embree user geometry: each part's transform over the
// shutter, its bound (step boxes and the sag of the rotation arcs), and the
// intersect/occluded callbacks that carry a ray into the part's prototype.
#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <limits>

#include "render/embree_world_impl.h"

namespace wingbeat::render {

void World::Impl::part_bounds(const RTCBoundsFunctionArguments* args) {
  const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
  *args->bounds_o = w.bounds[args->primID];
}

// The part's prototype scene and the ray in the part's frame.
const World::Impl::Prototype& World::Impl::local_ray(unsigned inst, RTCRayN* rays, unsigned n,
                                                     unsigned i, RTCRay& out) const {
  glm::quat q;
  glm::vec3 t;
  transform_at(inst, RTCRayN_time(rays, n, i), q, t);
  const glm::quat inverse = glm::conjugate(q);  // rigid: the inverse rotation, lengths kept
  const glm::vec3 o = inverse * (glm::vec3(RTCRayN_org_x(rays, n, i), RTCRayN_org_y(rays, n, i),
                                           RTCRayN_org_z(rays, n, i)) -
                                 t);
  const glm::vec3 d = inverse * glm::vec3(RTCRayN_dir_x(rays, n, i), RTCRayN_dir_y(rays, n, i),
                                          RTCRayN_dir_z(rays, n, i));
  out.org_x = o.x, out.org_y = o.y, out.org_z = o.z;
  out.dir_x = d.x, out.dir_y = d.y, out.dir_z = d.z;
  out.tnear = RTCRayN_tnear(rays, n, i), out.tfar = RTCRayN_tfar(rays, n, i);
  out.time = RTCRayN_time(rays, n, i);
  out.mask = RTCRayN_mask(rays, n, i), out.id = RTCRayN_id(rays, n, i), out.flags = 0;
  return prototypes[instances[inst].prototype];
}

void World::Impl::part_intersect(const RTCIntersectFunctionNArguments* args) {
  const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
  const unsigned n = args->N, inst = args->primID;
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, n);
  RTCIntersectContext* ctx = args->context;
  const unsigned outer = ctx->instID[0];
  ctx->instID[0] = inst;  // as an instance would push its ID
  for (unsigned i = 0; i < n && w.instances[inst].prototype >= 0; ++i) {
    if (args->valid[i] != -1) continue;
    RTCRayHit local;
    const Prototype& p = w.local_ray(inst, rays, n, i, local.ray);
    clear_hit(local.hit, 0);
    rtcIntersect1(p.scene, ctx, &local);
    if (local.hit.geomID == kInvalid) continue;
    RTCRayN_tfar(rays, n, i) = local.ray.tfar;
    RTCHitN_Ng_x(hits, n, i) = local.hit.Ng_x;  // in the part's frame, as an instance's
    RTCHitN_Ng_y(hits, n, i) = local.hit.Ng_y;
    RTCHitN_Ng_z(hits, n, i) = local.hit.Ng_z;
    RTCHitN_u(hits, n, i) = local.hit.u;
    RTCHitN_v(hits, n, i) = local.hit.v;
    RTCHitN_primID(hits, n, i) = local.hit.primID;
    RTCHitN_geomID(hits, n, i) = args->geomID;
    RTCHitN_instID(hits, n, i, 0) = inst;
  }
  ctx->instID[0] = outer;
}

void World::Impl::part_occluded(const RTCOccludedFunctionNArguments* args) {
  const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
  const unsigned n = args->N, inst = args->primID;
  RTCIntersectContext* ctx = args->context;
  const unsigned outer = ctx->instID[0];
  ctx->instID[0] = inst;
  for (unsigned i = 0; i < n && w.instances[inst].prototype >= 0; ++i) {
    if (args->valid[i] != -1) continue;
    RTCRay local;
    const Prototype& p = w.local_ray(inst, args->ray, n, i, local);
    rtcOccluded1(p.scene, ctx, &local);
    if (local.tfar < 0) RTCRayN_tfar(args->ray, n, i) = -std::numeric_limits<float>::infinity();
  }
  ctx->instID[0] = outer;
}

// Steps, slerp angles and shutter box of instance `inst` from its poses.
void World::Impl::set_motion(unsigned inst, const PartSteps& steps) {
  const size_t base = static_cast<size_t>(inst) * time_steps;
  for (int s = 0; s < time_steps; ++s) {
    const motion::RigidTransform& r = steps[std::min<size_t>(s, steps.size() - 1)];
    glm::quat q(static_cast<float>(r.rotation.w), static_cast<float>(r.rotation.x),
                static_cast<float>(r.rotation.y), static_cast<float>(r.rotation.z));
    q = glm::normalize(q);
    // The short way round, as Embree's slerp goes: q and −q are one rotation.
    if (s > 0 && glm::dot(q, rotation[base + s - 1]) < 0) q = -q;
    rotation[base + s] = q;
    translation[base + s] = glm::vec3(r.translation);
  }
  if (instances[inst].prototype < 0) {  // a skinned bird's part: drawn as a skin, not here
    const glm::vec3& t = translation[base];
    bounds[inst] = {t.x, t.y, t.z, 0, t.x, t.y, t.z, 0};
    return;
  }
  const Prototype& p = prototypes[static_cast<size_t>(instances[inst].prototype)];
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (int s = 0; s < time_steps; ++s)
    for (int c = 0; c < 8; ++c) {
      const glm::vec3 corner(c & 1 ? p.hi.x : p.lo.x, c & 2 ? p.hi.y : p.lo.y,
                             c & 4 ? p.hi.z : p.lo.z);
      const glm::vec3 x = rotation[base + s] * corner + translation[base + s];
      lo = glm::min(lo, x);
      hi = glm::max(hi, x);
    }
  // Between two steps a point turns on a circular arc about a fixed axis
  // (slerp), whose chord the step boxes contain; the arc leaves the chord
  // by at most radius · (1 − cos θ), θ the slerp angle. The arc point at
  // time f lies over the chord at some λ ≠ f while the translation moves
  // linearly at f, so the point also drifts from the steps' convex hull by
  // |f − λ| · |ΔT| ≤ (1 − cos θ) · |ΔT|.
  float sag = 0;
  const int segments = time_steps - 1;
  for (int s = 0; s < segments; ++s) {
    const float c = std::min(1.0f, glm::dot(rotation[base + s], rotation[base + s + 1]));
    const float theta = std::acos(c);
    slerp[static_cast<size_t>(inst) * segments + s] =
        theta > 1e-6f ? glm::vec2(theta, 1.0f / std::sin(theta)) : glm::vec2(0);
    const float drift = glm::length(translation[base + s + 1] - translation[base + s]);
    sag = std::max(sag, (p.radius + drift) * (1 - c));
  }
  // Float rounding in the ray's transform: a margin far below any pixel.
  const float margin = sag + 1e-5f * (p.radius + glm::length(translation[base]));
  bounds[inst] = {lo.x - margin, lo.y - margin, lo.z - margin, 0,
                  hi.x + margin, hi.y + margin, hi.z + margin, 0};
}

}  // namespace wingbeat::render
