// The bird parts as one Embree user geometry: each part's transform over the
// shutter, its bound (step boxes and the sag of the rotation arcs), and the
// intersect/occluded callbacks that carry a ray into the part's prototype.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <limits>
#include <stdexcept>

#include "render/embree_world_impl.h"
#include "render/part_ids.h"

namespace wingbeat::render {

void World::Impl::bird_bounds(const RTCBoundsFunctionArguments* args) {
  const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
  *args->bounds_o = w.bounds[args->primID];
}

unsigned World::Impl::parts_crossed(unsigned bird, RTCRayN* rays, unsigned n, unsigned i) const {
  const PartBoxes& b = part_boxes[bird];
  // Slabs, with Embree's guard against a zero direction component (so no
  // 0 · ∞), and tfar widened by a few ulps: a box may only be entered too
  // early, never missed, as Embree's robust traversal does.
  const auto inverse = [](float d) {
    return 1.0f / (std::abs(d) < 1e-18f ? std::copysign(1e-18f, d) : d);
  };
  const float ox = RTCRayN_org_x(rays, n, i), oy = RTCRayN_org_y(rays, n, i),
              oz = RTCRayN_org_z(rays, n, i);
  const float ix = inverse(RTCRayN_dir_x(rays, n, i)), iy = inverse(RTCRayN_dir_y(rays, n, i)),
              iz = inverse(RTCRayN_dir_z(rays, n, i));
  const float tnear = RTCRayN_tnear(rays, n, i), tfar = RTCRayN_tfar(rays, n, i) * 1.0000004f;
  unsigned crossed = 0;
  for (int k = 0; k < PartBoxes::kLanes; ++k) {
    const float x0 = (b.lo_x[k] - ox) * ix, x1 = (b.hi_x[k] - ox) * ix;
    const float y0 = (b.lo_y[k] - oy) * iy, y1 = (b.hi_y[k] - oy) * iy;
    const float z0 = (b.lo_z[k] - oz) * iz, z1 = (b.hi_z[k] - oz) * iz;
    const float enter = std::max({tnear, std::min(x0, x1), std::min(y0, y1), std::min(z0, z1)});
    const float leave = std::min({tfar, std::max(x0, x1), std::max(y0, y1), std::max(z0, z1)});
    crossed |= static_cast<unsigned>(enter <= leave) << k;
  }
  return crossed & live[bird];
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

// The parts whose boxes the ray crosses, in part order: each one's
// prototype is traced with the ray's tfar so far, so the nearest hit wins
// (and of two at exactly one distance, the lower part).
void World::Impl::bird_intersect(const RTCIntersectFunctionNArguments* args) {
  const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
  const unsigned n = args->N, bird = args->primID;
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, n);
  RTCIntersectContext* ctx = args->context;
  const unsigned outer = ctx->instID[0];
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    for (unsigned crossed = w.parts_crossed(bird, rays, n, i); crossed; crossed &= crossed - 1) {
      const unsigned inst = part_primitive(static_cast<int>(bird), std::countr_zero(crossed));
      ctx->instID[0] = inst;  // as an instance would push its ID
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
  }
  ctx->instID[0] = outer;
}

void World::Impl::bird_occluded(const RTCOccludedFunctionNArguments* args) {
  const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
  const unsigned n = args->N, bird = args->primID;
  RTCIntersectContext* ctx = args->context;
  const unsigned outer = ctx->instID[0];
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    for (unsigned crossed = w.parts_crossed(bird, args->ray, n, i); crossed;
         crossed &= crossed - 1) {
      const unsigned inst = part_primitive(static_cast<int>(bird), std::countr_zero(crossed));
      ctx->instID[0] = inst;
      RTCRay local;
      const Prototype& p = w.local_ray(inst, args->ray, n, i, local);
      rtcOccluded1(p.scene, ctx, &local);
      if (local.tfar >= 0) continue;
      RTCRayN_tfar(args->ray, n, i) = -std::numeric_limits<float>::infinity();
      break;
    }
  }
  ctx->instID[0] = outer;
}

template <class StepAt>
bool World::Impl::set_motion(unsigned inst, const StepAt& step) {
  const size_t base = static_cast<size_t>(inst) * time_steps;
  glm::quat* rot = rotation.data() + base;
  glm::vec3* shift = translation.data() + base;
  for (int s = 0; s < time_steps; ++s) {
    const motion::RigidTransform& r = step(s);
    glm::quat q(static_cast<float>(r.rotation.w), static_cast<float>(r.rotation.x),
                static_cast<float>(r.rotation.y), static_cast<float>(r.rotation.z));
    q = glm::normalize(q);
    // The short way round, as Embree's slerp goes: q and −q are one rotation.
    if (s > 0 && glm::dot(q, rot[s - 1]) < 0) q = -q;
    rot[s] = q;
    shift[s] = glm::vec3(r.translation);
  }
  // A skinned bird's part is drawn as a skin, not here.
  if (instances[inst].prototype < 0) return false;
  const Prototype& p = prototypes[static_cast<size_t>(instances[inst].prototype)];
  // Each step's box of the rotated part box: centre R·c + t, half extent
  // |R|·h (the box of its 8 corners, in a fifth of the operations).
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (int s = 0; s < time_steps; ++s) {
    const glm::mat3 m = glm::mat3_cast(rot[s]);
    const glm::vec3 c = m * p.centre + shift[s];
    const glm::vec3 h =
        glm::abs(m[0]) * p.half.x + glm::abs(m[1]) * p.half.y + glm::abs(m[2]) * p.half.z;
    lo = glm::min(lo, c - h);
    hi = glm::max(hi, c + h);
  }
  // Between two steps a point turns on a circular arc about a fixed axis
  // (slerp), whose chord the step boxes contain; the arc leaves the chord
  // by at most radius · (1 − cos θ), θ the slerp angle. The arc point at
  // time f lies over the chord at some λ ≠ f while the translation moves
  // linearly at f, so the point also drifts from the steps' convex hull by
  // |f − λ| · |ΔT| ≤ (1 − cos θ) · |ΔT|.
  float sag = 0;
  for (int s = 0; s + 1 < time_steps; ++s) {
    const float c = std::min(1.0f, glm::dot(rot[s], rot[s + 1]));
    const float drift = glm::length(shift[s + 1] - shift[s]);
    sag = std::max(sag, (p.radius + drift) * (1 - c));
  }
  // Float rounding in the ray's transform and in the box above: a margin
  // far below any pixel.
  const float margin = sag + 1e-5f * (p.radius + glm::length(shift[0]));
  const BirdPart bp = bird_part_of_primitive(inst);
  PartBoxes& box = part_boxes[static_cast<size_t>(bp.bird)];
  box.lo_x[bp.part] = lo.x - margin, box.lo_y[bp.part] = lo.y - margin;
  box.lo_z[bp.part] = lo.z - margin, box.hi_x[bp.part] = hi.x + margin;
  box.hi_y[bp.part] = hi.y + margin, box.hi_z[bp.part] = hi.z + margin;
  return true;
}

void World::Impl::set_bird_box(int bird, unsigned boxed) {
  const size_t b = static_cast<size_t>(bird);
  live[b] = static_cast<unsigned char>(boxed);
  const PartBoxes& box = part_boxes[b];
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (unsigned k = 0; k < PartBoxes::kLanes; ++k) {
    if (!(boxed >> k & 1)) continue;
    lo = glm::min(lo, glm::vec3(box.lo_x[k], box.lo_y[k], box.lo_z[k]));
    hi = glm::max(hi, glm::vec3(box.hi_x[k], box.hi_y[k], box.hi_z[k]));
  }
  if (!boxed) lo = hi = translation[static_cast<size_t>(part_primitive(bird, 0)) * time_steps];
  bounds[b] = {lo.x, lo.y, lo.z, 0, hi.x, hi.y, hi.z, 0};
}

template <class TransformAt>
void World::Impl::set_bird_motion(int bird, double spread, const TransformAt& at) {
  const TailFans& fans = tail_fans[static_cast<size_t>(bird)];
  const int tail = motion::index(motion::Part::Tail);
  if (!std::isnan(spread) && !fans.model->skin) {  // a skin has no part prototypes to swap
    const int k = geometry::tail_fan_index(*fans.model, spread);
    instances[part_primitive(bird, tail)].prototype = k < 0 ? fans.closed : fans.first_fan + k;
  }
  unsigned boxed = 0;
  for (int part = 0; part < motion::kPartCount; ++part)
    boxed |= static_cast<unsigned>(set_motion(
                 part_primitive(bird, part), [&](int s) -> const auto& { return at(part, s); }))
             << part;
  set_bird_box(bird, boxed);
  if (skin_of_bird.empty() || skin_of_bird[static_cast<size_t>(bird)] < 0) return;
  SkinnedBird& sb = skinned[static_cast<size_t>(skin_of_bird[static_cast<size_t>(bird)])];
  for (int s = 0; s < time_steps; ++s)
    for (int part = 0; part < motion::kPartCount; ++part)
      sb.steps[static_cast<size_t>(s)][static_cast<size_t>(part)] = at(part, s);
}

void World::set_bird(int bird, std::span<const motion::Pose> steps) {
  if (bird < 0 || static_cast<size_t>(bird) >= impl_->tail_fans.size() || steps.empty())
    throw std::logic_error("World::set_bird: no such bird, or no poses");
  // The tail's fan at the shutter's middle (a mesh per spread step).
  impl_->set_bird_motion(bird, steps[steps.size() / 2].state.tail_spread,
                         [&](int part, int s) -> const motion::RigidTransform& {
                           return steps[std::min<size_t>(s, steps.size() - 1)]
                               .part_to_world[static_cast<size_t>(part)];
                         });
}

void World::update(const std::vector<std::array<PartSteps, motion::kPartCount>>& poses,
                   const std::vector<double>* tail_spread) {
  Impl& w = *impl_;
  if (poses.size() != w.tail_fans.size())
    throw std::logic_error("World::update: pose count does not match the birds");
  // Birds are independent: each one's steps, angles and boxes on any thread.
  tbb::task_arena arena(w.threads > 0 ? w.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, poses.size(), 16), [&](const auto& range) {
      for (size_t b = range.begin(); b != range.end(); ++b) {
        const double spread = tail_spread && b < tail_spread->size()
                                  ? (*tail_spread)[b]
                                  : std::numeric_limits<double>::quiet_NaN();
        w.set_bird_motion(static_cast<int>(b), spread,
                          [&](int part, int s) -> const motion::RigidTransform& {
                            const PartSteps& steps = poses[b][static_cast<size_t>(part)];
                            return steps[std::min<size_t>(s, steps.size() - 1)];
                          });
      }
    });
  });
  commit();
}

void World::commit() {
  Impl& w = *impl_;
  if (!w.skinned.empty()) {
    tbb::task_arena arena(w.threads > 0 ? w.threads : tbb::task_arena::automatic);
    arena.execute([&] { w.pose_skins(); });
  }
  if (w.parts) rtcCommitGeometry(w.parts);
  rtcCommitScene(w.top);
  check_device(w.device, "updating the bird parts");
}

}  // namespace wingbeat::render
