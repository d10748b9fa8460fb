// The Embree world (with embree_parts.cpp and embree_raw_trace.cpp, the only
// files that speak Embree): the device, one prototype scene per bird-part
// mesh, the bird parts as one user geometry in a top-level scene, the routes
// as Bézier curves, and tracing rays into it.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <limits>
#include <map>
#include <stdexcept>

#include "render/cpu_isa.h"
#include "render/embree_world_impl.h"
#include "render/part_ids.h"
#include "render/surface_texture.h"

namespace wingbeat::render {
namespace {

constexpr int kRouteSplit = 32;

// Each cubic of a 3n+1 chain as kRouteSplit sub-cubics over equal parameter
// steps; the sub-cubic over [t0, t1] has the end points P(t0), P(t1) and
// inner points a third of (t1 − t0)·P' inwards (exact for cubics).
std::vector<glm::vec3> split_route(const std::vector<glm::vec3>& b) {
  std::vector<glm::vec3> out{b[0]};
  for (size_t s = 0; s + 3 < b.size(); s += 3) {
    auto p = [&](float t) {
      const float m = 1 - t;
      return m * m * m * b[s] + 3 * t * m * m * b[s + 1] + 3 * t * t * m * b[s + 2] +
             t * t * t * b[s + 3];
    };
    auto d = [&](float t) {
      const float m = 1 - t;
      return 3.0f * (m * m * (b[s + 1] - b[s]) + 2 * t * m * (b[s + 2] - b[s + 1]) +
                     t * t * (b[s + 3] - b[s + 2]));
    };
    const float h = 1.0f / kRouteSplit;
    for (int k = 0; k < kRouteSplit; ++k) {
      const float t0 = float(k) * h, t1 = float(k + 1) * h;
      out.push_back(p(t0) + d(t0) * (h / 3));
      out.push_back(p(t1) - d(t1) * (h / 3));
      out.push_back(p(t1));
    }
  }
  return out;
}

}  // namespace

World::Impl::Prototype World::Impl::build_prototype(const geometry::Mesh& mesh,
                                                    const geometry::Material& material) {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
  Prototype p;
  p.lo = glm::vec3(std::numeric_limits<float>::max());
  p.hi = -p.lo;
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh.positions[i][k];
    p.lo = glm::min(p.lo, mesh.positions[i]);
    p.hi = glm::max(p.hi, mesh.positions[i]);
  }
  if (mesh.positions.empty()) p.lo = p.hi = glm::vec3(0);
  p.centre = 0.5f * (p.lo + p.hi);
  p.half = 0.5f * (p.hi - p.lo);
  for (int c = 0; c < 8; ++c)
    p.radius =
        std::max(p.radius, glm::length(glm::vec3(c & 1 ? p.hi.x : p.lo.x, c & 2 ? p.hi.y : p.lo.y,
                                                 c & 4 ? p.hi.z : p.lo.z)));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangles.size()));
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = mesh.triangles[i][k];
  rtcCommitGeometry(g);
  p.scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(p.scene, RTC_BUILD_QUALITY_HIGH);
  rtcAttachGeometry(p.scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(p.scene);
  check_device(device, "building a bird-part prototype");
  p.mesh = &mesh;
  p.material = material;
  return p;
}

void World::Impl::add_route(const RouteCurve& r, unsigned id) {
  const size_t n = r.control_points.size();
  if (n < 4) return;
  auto vertices = [&](RTCGeometry g, float radius) {
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT4, 4 * sizeof(float), n));
    for (size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) v[4 * i + k] = r.control_points[i][k];
      v[4 * i + 3] = radius;
    }
  };
  auto attach = [&](RTCGeometry g, unsigned gid, SurfaceHit::Kind kind, glm::vec3 color) {
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(top, g, gid);
    rtcReleaseGeometry(g);
    curves[gid] = {color, kind};
  };
  // The route itself as Embree's round Bézier curve (float4 = x, y, z,
  // radius). Each cubic goes in split into kRouteSplit exact sub-cubics: the
  // same curve, but with tight bounds, so that the many rays passing near a
  // long curve's box do not all pay for a curve intersection (4x faster).
  const std::vector<glm::vec3> split = split_route(r.control_points);
  RTCGeometry curve = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ROUND_BEZIER_CURVE);
  {
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        curve, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), split.size()));
    for (size_t i = 0; i < split.size(); ++i) {
      for (int k = 0; k < 3; ++k) v[4 * i + k] = split[i][k];
      v[4 * i + 3] = r.radius;
    }
  }
  const size_t segments = (split.size() - 1) / 3;
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      curve, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, sizeof(unsigned), segments));
  for (size_t i = 0; i < segments; ++i) idx[i] = static_cast<unsigned>(3 * i);
  attach(curve, id, SurfaceHit::Kind::Route, r.color);
  if (!r.control_polygon) return;
  // Fig. 4.3 also shows the control polygon and the control points.
  RTCGeometry poly = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
  vertices(poly, 0.4f * r.radius);
  auto* pidx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      poly, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, sizeof(unsigned), n - 1));
  for (size_t i = 0; i + 1 < n; ++i) pidx[i] = static_cast<unsigned>(i);
  attach(poly, id + 1, SurfaceHit::Kind::ControlPoint, glm::vec3(0.15f));
  RTCGeometry points = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  vertices(points, 2.5f * r.radius);
  attach(points, id + 2, SurfaceHit::Kind::ControlPoint, glm::vec3(0.1f, 0.3f, 0.9f));
}

void World::Impl::resolve(unsigned geom, unsigned inst, unsigned prim, float u, float v,
                          glm::vec3 ng, const Ray& ray, float t, SurfaceHit& hit) const {
  hit.t = t;
  glm::vec3 ns = ng;
  if (inst != kInvalid && geom != parts_id) {
    resolve_prop(geom, prim, u, v, ns, hit);  // the props' instance (embree_props.cpp)
  } else if (inst != kInvalid) {
    const Instance& in = instances[inst];
    const Prototype& p = prototypes[in.prototype];
    const glm::uvec3 tri = p.mesh->triangles[prim];
    const float w = 1 - u - v;
    ns = w * p.mesh->normals[tri.x] + u * p.mesh->normals[tri.y] + v * p.mesh->normals[tri.z];
    hit.albedo = surface_albedo(*p.mesh, tri, u, v);
    hit.specular = p.material.specular;
    hit.roughness = p.material.roughness;
    // Normals come back in the part's frame: rotate them by the part's
    // transform at this ray's time (rigid, so no inverse transpose needed).
    glm::quat q;
    glm::vec3 shift;
    transform_at(inst, ray.time, q, shift);
    ng = q * ng;
    ns = q * ns;
    hit.kind = SurfaceHit::Kind::Bird;
    hit.bird = in.bird;
    hit.part = in.part;
  } else if (geom >= skin_first_id && geom - skin_first_id < skinned.size()) {
    resolve_skin(geom, prim, u, v, ray.time, ns, hit);  // a skinned bird (embree_skins.cpp)
  } else {
    const auto it = curves.find(geom);
    hit.kind = it != curves.end() ? it->second.kind : SurfaceHit::Kind::Route;
    hit.albedo = it != curves.end() ? it->second.color : glm::vec3(0.8f);
    hit.specular = 0.06f;
    hit.roughness = 0.3f;
  }
  ng = glm::normalize(ng);
  const float len = glm::length(ns);
  ns = len > 0 && std::isfinite(len) ? ns / len : ng;
  // Two-sided: face the viewer; keep the shading normal on the same side.
  if (glm::dot(ng, ray.dir) > 0) ng = -ng;
  if (glm::dot(ns, ng) < 0) ns = ns - 1.01f * glm::dot(ns, ng) * ng;
  hit.normal = glm::normalize(ns);
}

World::World(const WorldDesc& desc) : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  std::string config = "verbose=0";
  if (!desc.isa.empty()) config += ",isa=" + desc.isa;
  if (desc.threads > 0) config += ",threads=" + std::to_string(desc.threads);
  w.device = rtcNewDevice(config.c_str());
  if (!w.device) throw std::runtime_error("Embree refused its configuration '" + config + "'");
  w.isa = desc.isa.empty() ? cpu_isa() + " (auto)" : desc.isa;
  // Embree's 16-wide packets are its fastest on AVX-512 (the bench's Embree
  // alone: primary 7.4 vs 5.3 Mrays/s for 8, sun 16.9 vs 12.8); elsewhere
  // a 16-wide call is two 8-wide ones, so 8.
  w.packet = w.isa.rfind("avx512", 0) == 0 ? 16 : 8;
  w.time_steps = std::max(1, desc.time_steps);
  w.threads = desc.threads;
  w.top = rtcNewScene(w.device);
  rtcSetSceneFlags(w.top, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(w.top, RTC_BUILD_QUALITY_LOW);

  // Prototypes are shared: birds of one species point at one model.
  // A skinned model has no part prototypes: its birds are posed meshes
  // (embree_skins.cpp), their part instances empty (prototype −1).
  std::map<const geometry::BirdModel*, int> first_prototype;
  const int tail = motion::index(motion::Part::Tail);
  for (const geometry::BirdModel* model : desc.birds) {
    if (first_prototype.count(model)) continue;
    first_prototype[model] = model->skin ? -1 : static_cast<int>(w.prototypes.size());
    if (model->skin) continue;
    for (int part = 0; part < motion::kPartCount; ++part)
      w.prototypes.push_back(w.build_prototype(model->parts[part], model->materials[part]));
    for (const geometry::Mesh& fan : model->tail_fans)
      w.prototypes.push_back(w.build_prototype(fan, model->materials[tail]));
  }
  for (const geometry::BirdModel* model : desc.birds)
    w.tail_fans.push_back(
        {model, first_prototype[model] + tail, first_prototype[model] + motion::kPartCount});
  w.instances.resize(desc.birds.size() * motion::kPartCount);
  for (size_t b = 0; b < desc.birds.size(); ++b)
    for (int part = 0; part < motion::kPartCount; ++part) {
      const int bird = static_cast<int>(b), first = first_prototype[desc.birds[b]];
      w.instances[part_primitive(bird, part)] = {bird, part, first < 0 ? -1 : first + part};
    }
  const size_t n = w.instances.size();
  const size_t steps = static_cast<size_t>(w.time_steps);
  w.rotation.assign(n * steps, glm::quat(1, 0, 0, 0));
  w.translation.assign(n * steps, glm::vec3(0));
  const size_t birds = desc.birds.size();
  w.part_boxes.assign(birds, Impl::PartBoxes{});
  w.live.assign(birds, 0);
  w.bounds.assign(birds, RTCBounds{0, 0, 0, 0, 0, 0, 0, 0});
  if (n > 0) {
    w.parts = rtcNewGeometry(w.device, RTC_GEOMETRY_TYPE_USER);
    w.bird_primitives = birds >= desc.bird_primitives_from;
    const bool by_bird = w.bird_primitives;
    if (!by_bird && steps > 1) w.slerp.assign(n * (steps - 1), glm::vec2(0));
    rtcSetGeometryUserPrimitiveCount(w.parts, static_cast<unsigned>(by_bird ? birds : n));
    rtcSetGeometryUserData(w.parts, &w);
    rtcSetGeometryBoundsFunction(w.parts, by_bird ? &Impl::bird_bounds : &Impl::part_bounds,
                                 nullptr);
    rtcSetGeometryIntersectFunction(w.parts,
                                    by_bird ? &Impl::bird_intersect : &Impl::part_intersect);
    rtcSetGeometryOccludedFunction(w.parts, by_bird ? &Impl::bird_occluded : &Impl::part_occluded);
    rtcSetGeometryBuildQuality(w.parts, RTC_BUILD_QUALITY_LOW);
    w.parts_id = rtcAttachGeometry(w.top, w.parts);
  }
  unsigned route_id = w.parts_id + 1;
  for (const RouteCurve& r : desc.routes) {
    w.add_route(r, route_id);
    route_id += 3;
  }
  w.add_props(desc.props, route_id);
  w.add_skins(desc.birds, route_id + 1);
  check_device(w.device, "creating the scene");
}

World::~World() = default;

bool World::intersect(const Ray& ray, SurfaceHit& hit) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  copy_ray(rh.ray, 0, ray);
  clear_hit(rh.hit, 0);
  rtcIntersect1(impl_->top, &ctx, &rh);
  if (rh.hit.geomID == kInvalid) {
    hit.kind = SurfaceHit::Kind::None;
    return false;
  }
  impl_->resolve(rh.hit.geomID, rh.hit.instID[0], rh.hit.primID, rh.hit.u, rh.hit.v,
                 {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z}, ray, rh.ray.tfar, hit);
  return true;
}

bool World::occluded(const Ray& ray) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  copy_ray(r, 0, ray);
  rtcOccluded1(impl_->top, &ctx, &r);
  return r.tfar < 0;  // Embree sets tfar to −inf on a hit
}

template <int K>
void World::Impl::intersect_packet(const Ray* rays, int count, SurfaceHit* hits) const {
  alignas(64) int valid[K];
  alignas(64) typename Packet<K>::Hit rh;
  for (int i = 0; i < K; ++i) {
    valid[i] = i < count ? -1 : 0;
    copy_ray(rh.ray, i, rays[i < count ? i : 0]);
    clear_hit(rh.hit, i);
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  Packet<K>::intersect(valid, top, &ctx, &rh);
  resolve_hits(rh, rays, count, hits);
}

template <class H>
void World::Impl::resolve_hits(const H& rh, const Ray* rays, int count, SurfaceHit* hits) const {
  for (int i = 0; i < count; ++i) {
    if (rh.hit.geomID[i] == kInvalid) {
      hits[i].kind = SurfaceHit::Kind::None;
      continue;
    }
    resolve(rh.hit.geomID[i], rh.hit.instID[0][i], rh.hit.primID[i], rh.hit.u[i], rh.hit.v[i],
            {rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]}, rays[i], rh.ray.tfar[i], hits[i]);
  }
}

template <int K>
void World::Impl::occluded_packet(const Ray* rays, int count, unsigned char* blocked) const {
  alignas(64) int valid[K];
  alignas(64) typename Packet<K>::Shadow r;
  for (int i = 0; i < K; ++i) {
    valid[i] = i < count ? -1 : 0;
    copy_ray(r, i, rays[i < count ? i : 0]);
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  Packet<K>::occluded(valid, top, &ctx, &r);
  for (int i = 0; i < count; ++i) blocked[i] = r.tfar[i] < 0;
}

void World::intersect8(const Ray* rays, int count, SurfaceHit* hits) const {
  impl_->intersect_packet<8>(rays, count, hits);
}

void World::intersect_many(const Ray* rays, int count, SurfaceHit* hits) const {
  const int k = impl_->packet;
  for (int first = 0; first < count; first += k) {
    const int n = std::min(k, count - first);
    if (k == 16)
      impl_->intersect_packet<16>(rays + first, n, hits + first);
    else
      impl_->intersect_packet<8>(rays + first, n, hits + first);
  }
}

void World::occluded8(const Ray* rays, int count, bool* blocked) const {
  unsigned char b[8];
  impl_->occluded_packet<8>(rays, count, b);
  for (int i = 0; i < count; ++i) blocked[i] = b[i];
}

void World::occluded_many(const Ray* rays, size_t count, unsigned char* blocked) const {
  const size_t k = static_cast<size_t>(impl_->packet);
  for (size_t first = 0; first < count; first += k) {
    const int n = static_cast<int>(std::min(k, count - first));
    if (k == 16)
      impl_->occluded_packet<16>(rays + first, n, blocked + first);
    else
      impl_->occluded_packet<8>(rays + first, n, blocked + first);
  }
}

// RayBlock is RTCRay16, field by field.
static_assert(sizeof(RayBlock) == sizeof(RTCRay16) && alignof(RayBlock) == alignof(RTCRay16));
static_assert(offsetof(RayBlock, org_x) == offsetof(RTCRay16, org_x) &&
              offsetof(RayBlock, tnear) == offsetof(RTCRay16, tnear) &&
              offsetof(RayBlock, dir_x) == offsetof(RTCRay16, dir_x) &&
              offsetof(RayBlock, time) == offsetof(RTCRay16, time) &&
              offsetof(RayBlock, tfar) == offsetof(RTCRay16, tfar) &&
              offsetof(RayBlock, mask) == offsetof(RTCRay16, mask) &&
              offsetof(RayBlock, id) == offsetof(RTCRay16, id) &&
              offsetof(RayBlock, flags) == offsetof(RTCRay16, flags));
// HitBlock is RTCRayHit16, field by field (one instance level).
static_assert(RTC_MAX_INSTANCE_LEVEL_COUNT == 1 && sizeof(HitBlock) == sizeof(RTCRayHit16));
static_assert(offsetof(HitBlock, ng_x) == offsetof(RTCRayHit16, hit.Ng_x) &&
              offsetof(HitBlock, u) == offsetof(RTCRayHit16, hit.u) &&
              offsetof(HitBlock, v) == offsetof(RTCRayHit16, hit.v) &&
              offsetof(HitBlock, prim) == offsetof(RTCRayHit16, hit.primID) &&
              offsetof(HitBlock, geom) == offsetof(RTCRayHit16, hit.geomID) &&
              offsetof(HitBlock, inst) == offsetof(RTCRayHit16, hit.instID));

namespace {

// Lanes [first, first + 8) of a block as an RTCRay8: every field's eight
// floats copied whole (Embree takes 16-wide packets on AVX-512 only).
void half_block(const RayBlock& b, int first, RTCRay8& r) {
  const auto copy = [first](const auto& from, auto& to) {
    std::copy(from + first, from + first + 8, to);
  };
  copy(b.org_x, r.org_x), copy(b.org_y, r.org_y), copy(b.org_z, r.org_z);
  copy(b.tnear, r.tnear), copy(b.dir_x, r.dir_x), copy(b.dir_y, r.dir_y);
  copy(b.dir_z, r.dir_z), copy(b.time, r.time), copy(b.tfar, r.tfar);
  copy(b.mask, r.mask), copy(b.id, r.id), copy(b.flags, r.flags);
}

}  // namespace

void World::intersect_block(HitBlock& block, const Ray* rays, int count, SurfaceHit* hits) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  if (impl_->packet == 16) {
    alignas(64) int valid[16];
    for (int i = 0; i < 16; ++i) {
      valid[i] = i < count ? -1 : 0;
      block.geom[i] = block.inst[i] = kInvalid;
    }
    auto& rh = reinterpret_cast<RTCRayHit16&>(block);
    rtcIntersect16(valid, impl_->top, &ctx, &rh);
    impl_->resolve_hits(rh, rays, count, hits);
    return;
  }
  for (int first = 0; first < count; first += 8) {
    alignas(32) int valid[8];
    alignas(32) RTCRayHit8 rh;
    const int n = std::min(8, count - first);
    half_block(block.ray, first, rh.ray);
    for (int i = 0; i < 8; ++i) {
      valid[i] = i < n ? -1 : 0;
      clear_hit(rh.hit, i);
    }
    rtcIntersect8(valid, impl_->top, &ctx, &rh);
    impl_->resolve_hits(rh, rays + first, n, hits + first);
  }
}

void World::intersect_block(HitBlock& block, int count, SurfaceHit* hits) const {
  Ray rays[RayBlock::kLanes];  // only what resolve reads: direction and time
  for (int i = 0; i < count; ++i) {
    rays[i].dir = {block.ray.dir_x[i], block.ray.dir_y[i], block.ray.dir_z[i]};
    rays[i].time = block.ray.time[i];
  }
  intersect_block(block, rays, count, hits);
}

void World::occluded_blocks(RayBlock* blocks, size_t count, unsigned char* blocked) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  constexpr size_t kLanes = RayBlock::kLanes;
  for (size_t b = 0; b * kLanes < count; ++b) {
    const int n = static_cast<int>(std::min(kLanes, count - b * kLanes));
    RayBlock& block = blocks[b];
    unsigned char* out = blocked + b * kLanes;
    if (impl_->packet == 16) {
      alignas(64) int valid[16];
      for (int i = 0; i < 16; ++i) valid[i] = i < n ? -1 : 0;
      rtcOccluded16(valid, impl_->top, &ctx, reinterpret_cast<RTCRay16*>(&block));
      for (int i = 0; i < n; ++i) out[i] = block.tfar[i] < 0;
      continue;
    }
    for (int first = 0; first < n; first += 8) {
      alignas(32) int valid[8];
      alignas(32) RTCRay8 r;
      for (int i = 0; i < 8; ++i) valid[i] = first + i < n ? -1 : 0;
      half_block(block, first, r);
      rtcOccluded8(valid, impl_->top, &ctx, &r);
      for (int i = 0; i < 8 && first + i < n; ++i) out[first + i] = r.tfar[i] < 0;
    }
  }
}

int World::packet_width() const {
  return impl_->packet;
}

std::string World::embree_version() const {
  return RTC_VERSION_STRING;
}
std::string World::isa() const {
  return impl_->isa;
}

}  // namespace wingbeat::render
