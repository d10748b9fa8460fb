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
#include "render/simd8.h"

namespace wingbeat::render {

void World::Impl::bird_bounds(const RTCBoundsFunctionArguments* args) {
  const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
  *args->bounds_o = w.bounds[args->primID];
}

void World::Impl::part_bounds(const RTCBoundsFunctionArguments* args) {
  const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
  const BirdPart bp = bird_part_of_primitive(args->primID);
  const PartBoxes& b = w.part_boxes[static_cast<size_t>(bp.bird)];
  const int k = bp.part;
  if (w.live[static_cast<size_t>(bp.bird)] >> k & 1) {
    *args->bounds_o = {b.lo_x[k], b.lo_y[k], b.lo_z[k], 0, b.hi_x[k], b.hi_y[k], b.hi_z[k], 0};
    return;
  }
  // A skinned bird's part, drawn as its skin: a point no ray meets.
  const glm::vec3& t = w.translation[static_cast<size_t>(args->primID) * w.time_steps];
  *args->bounds_o = {t.x, t.y, t.z, 0, t.x, t.y, t.z, 0};
}

unsigned World::Impl::parts_crossed(unsigned bird, RTCRayN* rays, unsigned n, unsigned i,
                                    float (&enter)[PartBoxes::kLanes]) const {
  const PartBoxes& b = part_boxes[bird];
  // Slabs, with Embree's guard against a zero direction component (so no
  // 0 · ∞), and tfar widened by a few ulps: a box may only be entered too
  // early, never missed, as Embree's robust traversal does.
  const auto inverse = [](float d) {
    return 1.0f / (std::abs(d) < 1e-18f ? std::copysign(1e-18f, d) : d);
  };
  const float org[3] = {RTCRayN_org_x(rays, n, i), RTCRayN_org_y(rays, n, i),
                        RTCRayN_org_z(rays, n, i)};
  const float inv[3] = {inverse(RTCRayN_dir_x(rays, n, i)), inverse(RTCRayN_dir_y(rays, n, i)),
                        inverse(RTCRayN_dir_z(rays, n, i))};
  const float* lo[3] = {b.lo_x, b.lo_y, b.lo_z};
  const float* hi[3] = {b.hi_x, b.hi_y, b.hi_z};
  const float tfar = RTCRayN_tfar(rays, n, i) * 1.0000004f;
  // Four parts' slabs per SSE instruction, in two halves.
  unsigned crossed = 0;
  for (int h = 0; h < PartBoxes::kLanes; h += 4) {
    __m128 in = _mm_set1_ps(RTCRayN_tnear(rays, n, i)), out = _mm_set1_ps(tfar);
    for (int a = 0; a < 3; ++a) {
      const __m128 o = _mm_set1_ps(org[a]), k = _mm_set1_ps(inv[a]);
      const __m128 t0 = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(lo[a] + h), o), k);
      const __m128 t1 = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(hi[a] + h), o), k);
      in = _mm_max_ps(in, _mm_min_ps(t0, t1));
      out = _mm_min_ps(out, _mm_max_ps(t0, t1));
    }
    _mm_storeu_ps(enter + h, in);
    crossed |= static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(in, out))) << h;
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

bool World::Impl::hit_part(unsigned inst, const RTCIntersectFunctionNArguments* args,
                           unsigned i) const {
  const unsigned n = args->N;
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, n);
  args->context->instID[0] = inst;  // as an instance would push its ID
  RTCRayHit local;
  const Prototype& p = local_ray(inst, rays, n, i, local.ray);
  clear_hit(local.hit, 0);
  rtcIntersect1(p.scene, args->context, &local);
  if (local.hit.geomID == kInvalid) return false;
  RTCRayN_tfar(rays, n, i) = local.ray.tfar;
  RTCHitN_Ng_x(hits, n, i) = local.hit.Ng_x;  // in the part's frame, as an instance's
  RTCHitN_Ng_y(hits, n, i) = local.hit.Ng_y;
  RTCHitN_Ng_z(hits, n, i) = local.hit.Ng_z;
  RTCHitN_u(hits, n, i) = local.hit.u;
  RTCHitN_v(hits, n, i) = local.hit.v;
  RTCHitN_primID(hits, n, i) = local.hit.primID;
  RTCHitN_geomID(hits, n, i) = args->geomID;
  RTCHitN_instID(hits, n, i, 0) = inst;
  return true;
}

bool World::Impl::part_blocks(unsigned inst, const RTCOccludedFunctionNArguments* args,
                              unsigned i) const {
  args->context->instID[0] = inst;
  RTCRay local;
  const Prototype& p = local_ray(inst, args->ray, args->N, i, local);
  rtcOccluded1(p.scene, args->context, &local);
  if (local.tfar >= 0) return false;
  RTCRayN_tfar(args->ray, args->N, i) = -std::numeric_limits<float>::infinity();
  return true;
}

void World::Impl::part_intersect(const RTCIntersectFunctionNArguments* args) {
  const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
  const unsigned outer = args->context->instID[0];
  for (unsigned i = 0; i < args->N && w.instances[args->primID].prototype >= 0; ++i)
    if (args->valid[i] == -1) w.hit_part(args->primID, args, i);
  args->context->instID[0] = outer;
}

void World::Impl::part_occluded(const RTCOccludedFunctionNArguments* args) {
  const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
  const unsigned outer = args->context->instID[0];
  for (unsigned i = 0; i < args->N && w.instances[args->primID].prototype >= 0; ++i)
    if (args->valid[i] == -1) w.part_blocks(args->primID, args, i);
  args->context->instID[0] = outer;
}

namespace {
// The part of `crossed` whose box the ray enters first (the lower part of
// two entered at one distance), taken out of `crossed`.
unsigned nearest_part(unsigned& crossed, const float* enter) {
  unsigned best = static_cast<unsigned>(std::countr_zero(crossed));
  for (unsigned rest = crossed & (crossed - 1); rest; rest &= rest - 1) {
    const unsigned k = static_cast<unsigned>(std::countr_zero(rest));
    if (enter[k] < enter[best]) best = k;
  }
  crossed &= ~(1u << best);
  return best;
}
}  // namespace

// The parts whose boxes the ray crosses, nearest box first, as a BVH leaf
// is traversed: each one's prototype is traced with the ray's tfar so far,
// so the nearest hit wins, and a box entered beyond the hit so far is
// skipped.
void World::Impl::bird_intersect(const RTCIntersectFunctionNArguments* args) {
  const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
  const unsigned n = args->N, bird = args->primID;
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, n);
  const unsigned outer = args->context->instID[0];
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    float enter[PartBoxes::kLanes];
    for (unsigned crossed = w.parts_crossed(bird, rays, n, i, enter); crossed;) {
      const unsigned part = nearest_part(crossed, enter);
      if (enter[part] > RTCRayN_tfar(rays, n, i)) break;  // the rest lie farther still
      w.hit_part(part_primitive(static_cast<int>(bird), static_cast<int>(part)), args, i);
    }
  }
  args->context->instID[0] = outer;
}

void World::Impl::bird_occluded(const RTCOccludedFunctionNArguments* args) {
  const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
  const unsigned bird = args->primID;
  const unsigned outer = args->context->instID[0];
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    float enter[PartBoxes::kLanes];
    for (unsigned crossed = w.parts_crossed(bird, args->ray, args->N, i, enter); crossed;
         crossed &= crossed - 1)
      if (w.part_blocks(part_primitive(static_cast<int>(bird), std::countr_zero(crossed)), args, i))
        break;
  }
  args->context->instID[0] = outer;
}

namespace {

// Four of a bird's parts side by side, lane = part, in SSE registers.
__m128 dot4(const __m128 (&a)[4], const __m128 (&b)[4]) {
  // glm's dot of two quaternions, in its order of additions: (ww + xx) + (yy + zz).
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(a[0], b[0]), _mm_mul_ps(a[1], b[1])),
                    _mm_add_ps(_mm_mul_ps(a[2], b[2]), _mm_mul_ps(a[3], b[3])));
}
__m128 select4(__m128 mask, __m128 yes, __m128 no) {
  return _mm_or_ps(_mm_and_ps(mask, yes), _mm_andnot_ps(mask, no));
}
__m128 length4(__m128 x, __m128 y, __m128 z) {
  return _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(x, x), _mm_mul_ps(y, y)), _mm_mul_ps(z, z)));
}

}  // namespace

template <class TransformAt>
void World::Impl::set_parts(int bird, const TransformAt& at) {
  PartBoxes& box = part_boxes[static_cast<size_t>(bird)];
  const size_t first = static_cast<size_t>(part_primitive(bird, 0)) * time_steps;
  for (int h = 0; h < PartBoxes::kLanes; h += 4) {
    // Each lane's prototype box (centre, half extent) and its reach from
    // the pivot; lanes without a prototype are computed and never used.
    alignas(16) float centre[3][4] = {}, half[3][4] = {}, reach[4] = {};
    for (int k = h; k < h + 4 && k < motion::kPartCount; ++k) {
      const int proto = instances[part_primitive(bird, k)].prototype;
      if (proto < 0) continue;
      const Prototype& p = prototypes[static_cast<size_t>(proto)];
      for (int a = 0; a < 3; ++a) centre[a][k - h] = p.centre[a], half[a][k - h] = p.half[a];
      reach[k - h] = p.radius;
    }
    const __m128 radius = _mm_load_ps(reach);
    const __m128 big = _mm_set1_ps(std::numeric_limits<float>::max()), one = _mm_set1_ps(1);
    const __m128 sign = _mm_set1_ps(-0.0f);
    __m128 lo[3] = {big, big, big}, hi[3], sag = _mm_setzero_ps(), first_shift = sag;
    for (__m128& v : hi) v = _mm_xor_ps(big, sign);
    __m128 prev_q[4] = {}, prev_t[3] = {};
    for (int s = 0; s < time_steps; ++s) {
      alignas(16) float in_q[4][4] = {{1, 1, 1, 1}}, in_t[3][4] = {};  // (w, x, y, z); unused: 1
      for (int k = h; k < h + 4 && k < motion::kPartCount; ++k) {
        const motion::RigidTransform& r = at(k, s);
        in_q[0][k - h] = static_cast<float>(r.rotation.w);
        in_q[1][k - h] = static_cast<float>(r.rotation.x);
        in_q[2][k - h] = static_cast<float>(r.rotation.y);
        in_q[3][k - h] = static_cast<float>(r.rotation.z);
        for (int a = 0; a < 3; ++a) in_t[a][k - h] = static_cast<float>(r.translation[a]);
      }
      __m128 q[4], t[3];
      for (int c = 0; c < 4; ++c) q[c] = _mm_load_ps(in_q[c]);
      for (int a = 0; a < 3; ++a) t[a] = _mm_load_ps(in_t[a]);
      // glm::normalize, lane by lane the same operations (so the same bits).
      const __m128 len = _mm_sqrt_ps(dot4(q, q));
      const __m128 degenerate = _mm_cmple_ps(len, _mm_setzero_ps());
      const __m128 inv = _mm_div_ps(one, len);
      for (int c = 0; c < 4; ++c)
        q[c] = select4(degenerate, c == 0 ? one : _mm_setzero_ps(), _mm_mul_ps(q[c], inv));
      if (s > 0) {
        // The short way round, as Embree's slerp goes: q and −q are one rotation.
        const __m128 flip = _mm_and_ps(_mm_cmplt_ps(dot4(q, prev_q), _mm_setzero_ps()), sign);
        for (__m128& c : q) c = _mm_xor_ps(c, flip);
        // Between two steps a point turns on a circular arc about a fixed
        // axis (slerp), whose chord the step boxes contain; the arc leaves the
        // chord by at most radius · (1 − cos θ), θ the slerp angle. The arc
        // point at time f lies over the chord at some λ ≠ f while the
        // translation moves linearly at f, so the point also drifts from the
        // steps' convex hull by |f − λ| · |ΔT| ≤ (1 − cos θ) · |ΔT|.
        const __m128 cosine = _mm_min_ps(one, dot4(q, prev_q));
        const __m128 drift = length4(_mm_sub_ps(t[0], prev_t[0]), _mm_sub_ps(t[1], prev_t[1]),
                                     _mm_sub_ps(t[2], prev_t[2]));
        sag = _mm_max_ps(sag, _mm_mul_ps(_mm_add_ps(radius, drift), _mm_sub_ps(one, cosine)));
      } else {
        first_shift = length4(t[0], t[1], t[2]);
      }
      alignas(16) float out_q[4][4], out_t[3][4];
      for (int c = 0; c < 4; ++c) _mm_store_ps(out_q[c], q[c]);
      for (int a = 0; a < 3; ++a) _mm_store_ps(out_t[a], t[a]);
      for (int k = h; k < h + 4 && k < motion::kPartCount; ++k) {
        const size_t i = first + static_cast<size_t>(k * time_steps + s);
        rotation[i] = glm::quat(out_q[0][k - h], out_q[1][k - h], out_q[2][k - h], out_q[3][k - h]);
        translation[i] = glm::vec3(out_t[0][k - h], out_t[1][k - h], out_t[2][k - h]);
      }
      // The step's box of the rotated part box: centre R·c + t, half extent
      // |R|·h (the box of its 8 corners), R as glm::mat3_cast makes it.
      const __m128 two = _mm_set1_ps(2), w = q[0], x = q[1], y = q[2], z = q[3];
      const auto twice = [&](__m128 a, __m128 b) { return _mm_mul_ps(two, _mm_add_ps(a, b)); };
      const auto twice_diff = [&](__m128 a, __m128 b) { return _mm_mul_ps(two, _mm_sub_ps(a, b)); };
      const __m128 xx = _mm_mul_ps(x, x), yy = _mm_mul_ps(y, y), zz = _mm_mul_ps(z, z);
      const __m128 xz = _mm_mul_ps(x, z), xy = _mm_mul_ps(x, y), yz = _mm_mul_ps(y, z);
      const __m128 wx = _mm_mul_ps(w, x), wy = _mm_mul_ps(w, y), wz = _mm_mul_ps(w, z);
      const __m128 m[3][3] = {{_mm_sub_ps(one, twice(yy, zz)), twice(xy, wz), twice_diff(xz, wy)},
                              {twice_diff(xy, wz), _mm_sub_ps(one, twice(xx, zz)), twice(yz, wx)},
                              {twice(xz, wy), twice_diff(yz, wx), _mm_sub_ps(one, twice(xx, yy))}};
      for (int a = 0; a < 3; ++a) {
        const __m128 c =
            _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(m[0][a], _mm_load_ps(centre[0])),
                                             _mm_mul_ps(m[1][a], _mm_load_ps(centre[1]))),
                                  _mm_mul_ps(m[2][a], _mm_load_ps(centre[2]))),
                       t[a]);
        const __m128 e =
            _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_andnot_ps(sign, m[0][a]), _mm_load_ps(half[0])),
                                  _mm_mul_ps(_mm_andnot_ps(sign, m[1][a]), _mm_load_ps(half[1]))),
                       _mm_mul_ps(_mm_andnot_ps(sign, m[2][a]), _mm_load_ps(half[2])));
        lo[a] = _mm_min_ps(lo[a], _mm_sub_ps(c, e));
        hi[a] = _mm_max_ps(hi[a], _mm_add_ps(c, e));
      }
      for (int c = 0; c < 4; ++c) prev_q[c] = q[c];
      for (int a = 0; a < 3; ++a) prev_t[a] = t[a];
    }
    // Float rounding in the ray's transform and in the box above: a margin
    // far below any pixel.
    const __m128 margin =
        _mm_add_ps(sag, _mm_mul_ps(_mm_set1_ps(1e-5f), _mm_add_ps(radius, first_shift)));
    _mm_store_ps(box.lo_x + h, _mm_sub_ps(lo[0], margin));
    _mm_store_ps(box.lo_y + h, _mm_sub_ps(lo[1], margin));
    _mm_store_ps(box.lo_z + h, _mm_sub_ps(lo[2], margin));
    _mm_store_ps(box.hi_x + h, _mm_add_ps(hi[0], margin));
    _mm_store_ps(box.hi_y + h, _mm_add_ps(hi[1], margin));
    _mm_store_ps(box.hi_z + h, _mm_add_ps(hi[2], margin));
  }
  if (slerp.empty()) return;  // found where a ray needs them (a primitive per bird)
  const int segments = time_steps - 1;
  for (int k = 0; k < motion::kPartCount; ++k) {
    const size_t inst = static_cast<size_t>(part_primitive(bird, k));
    const glm::quat* q = rotation.data() + inst * time_steps;
    for (int s = 0; s < segments; ++s) slerp[inst * segments + s] = slerp_angle(q[s], q[s + 1]);
  }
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
  set_parts(bird, at);
  unsigned boxed = 0;  // a skinned bird's parts are drawn as its skin, not here
  for (int part = 0; part < motion::kPartCount; ++part)
    boxed |= static_cast<unsigned>(instances[part_primitive(bird, part)].prototype >= 0) << part;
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
