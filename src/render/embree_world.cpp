// The one file that speaks Embree (as Mitsuba keeps scene_embree.inl): the
// device, one prototype scene per bird-part mesh, one instance per part of
// each bird in a dynamic top-level scene, and the routes as Bézier curves.
#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <limits>
#include <map>
#include <stdexcept>

#include "render/world.h"

namespace wingbeat::render {
namespace {

constexpr unsigned kInvalid = RTC_INVALID_GEOMETRY_ID;

void check(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("Embree failed while ") + what + " (error " +
                             std::to_string(static_cast<int>(e)) + ")");
}

std::string best_cpu_isa() {
  // Debian's Embree carries SSE2 … AVX-512 kernels and picks the best the CPU
  // has; report the same choice.
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return "avx512";
  if (__builtin_cpu_supports("avx2")) return "avx2";
  if (__builtin_cpu_supports("avx")) return "avx";
  if (__builtin_cpu_supports("sse4.2")) return "sse4.2";
  return "sse2";
}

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

// Each bird part is one primitive of a single user geometry, not an Embree
// instance: Embree bounds a quaternion-interpolated instance by root-finding
// on every corner of every time segment (about 0.7 ms per part at 5 time
// steps, 5 s a frame for 1000 birds), and its motion-blur builder splits in
// time. Here a part's bound is its box over the whole shutter (the step boxes
// and the sag of the rotation arcs between them), the top level is a static
// BVH rebuilt in about a millisecond, and the part's intersector interpolates
// its transform at the ray's time exactly as Embree's instances do: rotation
// by slerp (on the sphere, so a fast wing does not shrink), translation
// linearly. The ray then goes into the part's prototype scene, built once.
struct World::Impl {
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  std::string isa;
  int time_steps = 1;
  int threads = 0;

  struct Prototype {
    RTCScene scene = nullptr;
    const geometry::Mesh* mesh = nullptr;
    geometry::Material material;
    glm::vec3 lo{0}, hi{0};  // the mesh's box in the part's frame
    float radius = 0;        // farthest corner of that box from the pivot
  };
  std::vector<Prototype> prototypes;

  struct Instance {
    int bird = 0, part = 0, prototype = 0;
  };
  std::vector<Instance> instances;  // primitive ID = index (bird * 7 + part)
  RTCGeometry parts = nullptr;      // the user geometry of all instances
  unsigned parts_id = 0;

  // Per instance and time step, the part's transform in float, each
  // quaternion on the same hemisphere as the step before it.
  std::vector<glm::quat> rotation;
  std::vector<glm::vec3> translation;
  // Per instance and time segment: the slerp angle θ and 1/sin θ (θ = 0:
  // no rotation in the segment).
  std::vector<glm::vec2> slerp;
  std::vector<RTCBounds> bounds;  // per instance, over the whole shutter

  struct Curve {
    glm::vec3 color;
    SurfaceHit::Kind kind;
  };
  std::map<unsigned, Curve> curves;  // geometry ID → route drawing

  ~Impl() {
    if (parts) rtcReleaseGeometry(parts);
    for (Prototype& p : prototypes) rtcReleaseScene(p.scene);
    if (top) rtcReleaseScene(top);
    if (device) rtcReleaseDevice(device);
  }

  // The part's transform (part → world) at shutter position `time` ∈ [0, 1],
  // interpolated as Embree interpolates a quaternion-decomposed instance.
  void transform_at(unsigned inst, float time, glm::quat& q, glm::vec3& t) const {
    const size_t base = static_cast<size_t>(inst) * time_steps;
    const int segments = time_steps - 1;
    if (segments == 0) {
      q = rotation[base];
      t = translation[base];
      return;
    }
    const float x = std::clamp(time, 0.0f, 1.0f) * static_cast<float>(segments);
    const int s = std::min(static_cast<int>(x), segments - 1);
    const float f = x - static_cast<float>(s);
    const glm::quat& q0 = rotation[base + s];
    const glm::quat& q1 = rotation[base + s + 1];
    const glm::vec2 k = slerp[static_cast<size_t>(inst) * segments + s];
    if (k.x > 0) {
      const float a = std::sin((1 - f) * k.x) * k.y, b = std::sin(f * k.x) * k.y;
      q = glm::quat(a * q0.w + b * q1.w, a * q0.x + b * q1.x, a * q0.y + b * q1.y,
                    a * q0.z + b * q1.z);
    } else {
      q = q0;
    }
    const glm::vec3& t0 = translation[base + s];
    t = t0 + (translation[base + s + 1] - t0) * f;
  }

  static void part_bounds(const RTCBoundsFunctionArguments* args) {
    const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
    *args->bounds_o = w.bounds[args->primID];
  }

  // The part's prototype scene and the ray in the part's frame.
  const Prototype& local_ray(unsigned inst, RTCRayN* rays, unsigned n, unsigned i,
                             RTCRay& out) const {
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

  static void part_intersect(const RTCIntersectFunctionNArguments* args) {
    const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
    const unsigned n = args->N, inst = args->primID;
    RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, n);
    RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, n);
    RTCIntersectContext* ctx = args->context;
    const unsigned outer = ctx->instID[0];
    ctx->instID[0] = inst;  // as an instance would push its ID
    for (unsigned i = 0; i < n; ++i) {
      if (args->valid[i] != -1) continue;
      RTCRayHit local;
      const Prototype& p = w.local_ray(inst, rays, n, i, local.ray);
      local.hit.geomID = kInvalid;
      local.hit.instID[0] = kInvalid;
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

  static void part_occluded(const RTCOccludedFunctionNArguments* args) {
    const Impl& w = *static_cast<const Impl*>(args->geometryUserPtr);
    const unsigned n = args->N, inst = args->primID;
    RTCIntersectContext* ctx = args->context;
    const unsigned outer = ctx->instID[0];
    ctx->instID[0] = inst;
    for (unsigned i = 0; i < n; ++i) {
      if (args->valid[i] != -1) continue;
      RTCRay local;
      const Prototype& p = w.local_ray(inst, args->ray, n, i, local);
      rtcOccluded1(p.scene, ctx, &local);
      if (local.tfar < 0) RTCRayN_tfar(args->ray, n, i) = -std::numeric_limits<float>::infinity();
    }
    ctx->instID[0] = outer;
  }

  // Steps, slerp angles and shutter box of instance `inst` from its poses.
  void set_motion(unsigned inst, const PartSteps& steps) {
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
    const Prototype& p = prototypes[instances[inst].prototype];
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

  Prototype build_prototype(const geometry::Mesh& mesh, const geometry::Material& material) {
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
    for (int c = 0; c < 8; ++c)
      p.radius =
          std::max(p.radius, glm::length(glm::vec3(c & 1 ? p.hi.x : p.lo.x, c & 2 ? p.hi.y : p.lo.y,
                                                   c & 4 ? p.hi.z : p.lo.z)));
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                mesh.triangles.size()));
    for (size_t i = 0; i < mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) idx[3 * i + k] = mesh.triangles[i][k];
    rtcCommitGeometry(g);
    p.scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(p.scene, RTC_BUILD_QUALITY_HIGH);
    rtcAttachGeometry(p.scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(p.scene);
    check(device, "building a bird-part prototype");
    p.mesh = &mesh;
    p.material = material;
    return p;
  }

  void add_route(const RouteCurve& r, unsigned id) {
    const size_t n = r.control_points.size();
    if (n < 4) return;
    auto vertices = [&](RTCGeometry g, float radius) {
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
          g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), n));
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

  void resolve(unsigned geom, unsigned inst, unsigned prim, float u, float v, glm::vec3 ng,
               const Ray& ray, float t, SurfaceHit& hit) const {
    hit.t = t;
    glm::vec3 ns = ng;
    if (inst != kInvalid) {
      const Instance& in = instances[inst];
      const Prototype& p = prototypes[in.prototype];
      const glm::uvec3 tri = p.mesh->triangles[prim];
      const float w = 1 - u - v;
      ns = w * p.mesh->normals[tri.x] + u * p.mesh->normals[tri.y] + v * p.mesh->normals[tri.z];
      hit.albedo =
          w * p.mesh->colors[tri.x] + u * p.mesh->colors[tri.y] + v * p.mesh->colors[tri.z];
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
};

World::World(const WorldDesc& desc) : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  std::string config = "verbose=0";
  if (!desc.isa.empty()) config += ",isa=" + desc.isa;
  if (desc.threads > 0) config += ",threads=" + std::to_string(desc.threads);
  w.device = rtcNewDevice(config.c_str());
  if (!w.device) throw std::runtime_error("Embree refused its configuration '" + config + "'");
  w.isa = desc.isa.empty() ? best_cpu_isa() + " (auto)" : desc.isa;
  w.time_steps = std::max(1, desc.time_steps);
  w.threads = desc.threads;
  w.top = rtcNewScene(w.device);
  rtcSetSceneFlags(w.top, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(w.top, RTC_BUILD_QUALITY_LOW);

  // Prototypes are shared: birds of one species point at one model.
  std::map<const geometry::BirdModel*, int> first_prototype;
  for (const geometry::BirdModel* model : desc.birds) {
    if (first_prototype.count(model)) continue;
    first_prototype[model] = static_cast<int>(w.prototypes.size());
    for (int part = 0; part < motion::kPartCount; ++part)
      w.prototypes.push_back(w.build_prototype(model->parts[part], model->materials[part]));
  }
  for (size_t b = 0; b < desc.birds.size(); ++b)
    for (int part = 0; part < motion::kPartCount; ++part)
      w.instances.push_back({static_cast<int>(b), part, first_prototype[desc.birds[b]] + part});
  const size_t n = w.instances.size();
  const size_t steps = static_cast<size_t>(w.time_steps);
  w.rotation.assign(n * steps, glm::quat(1, 0, 0, 0));
  w.translation.assign(n * steps, glm::vec3(0));
  w.slerp.assign(n * (steps - 1), glm::vec2(0));
  w.bounds.assign(n, RTCBounds{0, 0, 0, 0, 0, 0, 0, 0});
  if (n > 0) {
    w.parts = rtcNewGeometry(w.device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(w.parts, static_cast<unsigned>(n));
    rtcSetGeometryUserData(w.parts, &w);
    rtcSetGeometryBoundsFunction(w.parts, &Impl::part_bounds, nullptr);
    rtcSetGeometryIntersectFunction(w.parts, &Impl::part_intersect);
    rtcSetGeometryOccludedFunction(w.parts, &Impl::part_occluded);
    rtcSetGeometryBuildQuality(w.parts, RTC_BUILD_QUALITY_LOW);
    w.parts_id = rtcAttachGeometry(w.top, w.parts);
  }
  unsigned route_id = w.parts_id + 1;
  for (const RouteCurve& r : desc.routes) {
    w.add_route(r, route_id);
    route_id += 3;
  }
  check(w.device, "creating the scene");
}

World::~World() = default;

void World::update(const std::vector<std::array<PartSteps, motion::kPartCount>>& poses) {
  Impl& w = *impl_;
  if (poses.size() * motion::kPartCount != w.instances.size())
    throw std::logic_error("World::update: pose count does not match the birds");
  if (w.instances.empty()) {
    rtcCommitScene(w.top);
    return;
  }
  // Parts are independent: each one's steps, angles and box on any thread.
  tbb::task_arena arena(w.threads > 0 ? w.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, w.instances.size(), 64),
                      [&](const auto& range) {
                        for (size_t i = range.begin(); i != range.end(); ++i) {
                          const Impl::Instance& in = w.instances[i];
                          w.set_motion(static_cast<unsigned>(i), poses[in.bird][in.part]);
                        }
                      });
  });
  rtcCommitGeometry(w.parts);
  rtcCommitScene(w.top);
  check(w.device, "updating the bird parts");
}

bool World::intersect(const Ray& ray, SurfaceHit& hit) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = ray.org.x, rh.ray.org_y = ray.org.y, rh.ray.org_z = ray.org.z;
  rh.ray.dir_x = ray.dir.x, rh.ray.dir_y = ray.dir.y, rh.ray.dir_z = ray.dir.z;
  rh.ray.tnear = ray.tnear, rh.ray.tfar = ray.tfar, rh.ray.time = ray.time;
  rh.ray.mask = ~0u, rh.ray.flags = 0, rh.ray.id = 0;
  rh.hit.geomID = kInvalid;
  rh.hit.instID[0] = kInvalid;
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
  r.org_x = ray.org.x, r.org_y = ray.org.y, r.org_z = ray.org.z;
  r.dir_x = ray.dir.x, r.dir_y = ray.dir.y, r.dir_z = ray.dir.z;
  r.tnear = ray.tnear, r.tfar = ray.tfar, r.time = ray.time;
  r.mask = ~0u, r.flags = 0, r.id = 0;
  rtcOccluded1(impl_->top, &ctx, &r);
  return r.tfar < 0;  // Embree sets tfar to −inf on a hit
}

void World::intersect8(const Ray* rays, int count, SurfaceHit* hits) const {
  alignas(32) int valid[8];
  alignas(32) RTCRayHit8 rh;
  for (int i = 0; i < 8; ++i) {
    valid[i] = i < count ? -1 : 0;
    const Ray& r = rays[i < count ? i : 0];
    rh.ray.org_x[i] = r.org.x, rh.ray.org_y[i] = r.org.y, rh.ray.org_z[i] = r.org.z;
    rh.ray.dir_x[i] = r.dir.x, rh.ray.dir_y[i] = r.dir.y, rh.ray.dir_z[i] = r.dir.z;
    rh.ray.tnear[i] = r.tnear, rh.ray.tfar[i] = r.tfar, rh.ray.time[i] = r.time;
    rh.ray.mask[i] = ~0u, rh.ray.flags[i] = 0, rh.ray.id[i] = static_cast<unsigned>(i);
    rh.hit.geomID[i] = kInvalid;
    rh.hit.instID[0][i] = kInvalid;
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect8(valid, impl_->top, &ctx, &rh);
  for (int i = 0; i < count; ++i) {
    if (rh.hit.geomID[i] == kInvalid) {
      hits[i].kind = SurfaceHit::Kind::None;
      continue;
    }
    impl_->resolve(rh.hit.geomID[i], rh.hit.instID[0][i], rh.hit.primID[i], rh.hit.u[i],
                   rh.hit.v[i], {rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]}, rays[i],
                   rh.ray.tfar[i], hits[i]);
  }
}

void World::occluded8(const Ray* rays, int count, bool* blocked) const {
  alignas(32) int valid[8];
  alignas(32) RTCRay8 r8;
  for (int i = 0; i < 8; ++i) {
    valid[i] = i < count ? -1 : 0;
    const Ray& r = rays[i < count ? i : 0];
    r8.org_x[i] = r.org.x, r8.org_y[i] = r.org.y, r8.org_z[i] = r.org.z;
    r8.dir_x[i] = r.dir.x, r8.dir_y[i] = r.dir.y, r8.dir_z[i] = r.dir.z;
    r8.tnear[i] = r.tnear, r8.tfar[i] = r.tfar, r8.time[i] = r.time;
    r8.mask[i] = ~0u, r8.flags[i] = 0, r8.id[i] = static_cast<unsigned>(i);
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcOccluded8(valid, impl_->top, &ctx, &r8);
  for (int i = 0; i < count; ++i) blocked[i] = r8.tfar[i] < 0;
}

namespace {

// Embree's ray structures, one lane at a time.
template <class R>
void set_ray(R& r, int i, const Ray& ray) {
  r.org_x[i] = ray.org.x, r.org_y[i] = ray.org.y, r.org_z[i] = ray.org.z;
  r.dir_x[i] = ray.dir.x, r.dir_y[i] = ray.dir.y, r.dir_z[i] = ray.dir.z;
  r.tnear[i] = ray.tnear, r.tfar[i] = ray.tfar, r.time[i] = ray.time;
  r.mask[i] = ~0u, r.flags[i] = 0, r.id[i] = static_cast<unsigned>(i);
}
void set_ray(RTCRay& r, int, const Ray& ray) {
  r.org_x = ray.org.x, r.org_y = ray.org.y, r.org_z = ray.org.z;
  r.dir_x = ray.dir.x, r.dir_y = ray.dir.y, r.dir_z = ray.dir.z;
  r.tnear = ray.tnear, r.tfar = ray.tfar, r.time = ray.time;
  r.mask = ~0u, r.flags = 0, r.id = 0;
}
template <class H>
void clear_hit(H& h, int i) {
  h.geomID[i] = kInvalid;
  h.instID[0][i] = kInvalid;
}
void clear_hit(RTCHit& h, int) {
  h.geomID = kInvalid;
  h.instID[0] = kInvalid;
}

// One call's worth of rays in Embree's layout, for each way of tracing.
template <int K>
struct Packet;
template <>
struct Packet<1> {
  using Hit = RTCRayHit;
  using Shadow = RTCRay;
  static void intersect(const int*, RTCScene s, RTCIntersectContext* c, Hit* p) {
    rtcIntersect1(s, c, p);
  }
  static void occluded(const int*, RTCScene s, RTCIntersectContext* c, Shadow* p) {
    rtcOccluded1(s, c, p);
  }
};
template <>
struct Packet<4> {
  using Hit = RTCRayHit4;
  using Shadow = RTCRay4;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, Hit* p) {
    rtcIntersect4(v, s, c, p);
  }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Shadow* p) {
    rtcOccluded4(v, s, c, p);
  }
};
template <>
struct Packet<8> {
  using Hit = RTCRayHit8;
  using Shadow = RTCRay8;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, Hit* p) {
    rtcIntersect8(v, s, c, p);
  }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Shadow* p) {
    rtcOccluded8(v, s, c, p);
  }
};
template <>
struct Packet<16> {
  using Hit = RTCRayHit16;
  using Shadow = RTCRay16;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, Hit* p) {
    rtcIntersect16(v, s, c, p);
  }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Shadow* p) {
    rtcOccluded16(v, s, c, p);
  }
};

// Rays in groups of K (the last group partly valid): ray i is lane i % K of
// group i / K.
template <int K, class Item>
std::vector<Item> lay_out(const std::vector<Ray>& rays, bool with_hit) {
  std::vector<Item> items((rays.size() + K - 1) / K);
  for (size_t g = 0; g < items.size(); ++g)
    for (int i = 0; i < K; ++i) {
      const size_t r = std::min(g * K + i, rays.size() - 1);  // pad with a valid ray
      if constexpr (requires(Item it) { it.ray; }) {
        set_ray(items[g].ray, i, rays[r]);
        if (with_hit) clear_hit(items[g].hit, i);
      } else {
        set_ray(items[g], i, rays[r]);
      }
    }
  return items;
}

// Passes over `items`, each from a fresh copy of `pristine`, each traced by
// `trace(context, unit)` for units [0, units) in parallel; the fastest pass
// in seconds.
template <class Item, class Trace>
double best_pass(const std::vector<Item>& pristine, std::vector<Item>& items, size_t units,
                 bool coherent, size_t grain, int threads, double min_seconds, Trace trace) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  double best = std::numeric_limits<double>::infinity(), total = 0;
  for (int pass = 0; pass < 2 || (total < min_seconds && pass < 100); ++pass) {
    std::copy(pristine.begin(), pristine.end(), items.begin());
    const auto start = std::chrono::steady_clock::now();
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, units, grain), [&](const auto& range) {
        _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
        _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        if (coherent) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        for (size_t i = range.begin(); i != range.end(); ++i) trace(ctx, i);
      });
    });
    const double dt =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::min(best, dt);
    total += dt;
  }
  return best;
}

constexpr size_t kRaysPerTask = 256;  // about one tile row's samples
constexpr unsigned kStreamRun = 64;   // rays per rtcIntersect1M call

template <int K>
double time_packets(RTCScene scene, const std::vector<Ray>& rays, const RawTrace& how, int threads,
                    double min_seconds) {
  alignas(64) int full[K], last[K];
  const size_t groups = (rays.size() + K - 1) / K;
  const size_t in_last = rays.size() - (groups - 1) * K;
  for (int i = 0; i < K; ++i) {
    full[i] = -1;
    last[i] = size_t(i) < in_last ? -1 : 0;
  }
  const size_t grain = std::max<size_t>(1, kRaysPerTask / K);
  if (how.query == RawTrace::Query::Intersect) {
    using Hit = typename Packet<K>::Hit;
    const std::vector<Hit> pristine = lay_out<K, Hit>(rays, true);
    std::vector<Hit> items(pristine.size());
    return best_pass(pristine, items, groups, how.coherent, grain, threads, min_seconds,
                     [&](RTCIntersectContext& ctx, size_t i) {
                       Packet<K>::intersect(i + 1 == groups ? last : full, scene, &ctx, &items[i]);
                     });
  }
  using Shadow = typename Packet<K>::Shadow;
  const std::vector<Shadow> pristine = lay_out<K, Shadow>(rays, false);
  std::vector<Shadow> items(pristine.size());
  return best_pass(pristine, items, groups, how.coherent, grain, threads, min_seconds,
                   [&](RTCIntersectContext& ctx, size_t i) {
                     Packet<K>::occluded(i + 1 == groups ? last : full, scene, &ctx, &items[i]);
                   });
}

double time_stream(RTCScene scene, const std::vector<Ray>& rays, const RawTrace& how, int threads,
                   double min_seconds) {
  const size_t runs = (rays.size() + kStreamRun - 1) / kStreamRun;
  const size_t grain = std::max<size_t>(1, kRaysPerTask / kStreamRun);
  auto length = [&](size_t run) {
    return static_cast<unsigned>(std::min<size_t>(kStreamRun, rays.size() - run * kStreamRun));
  };
  if (how.query == RawTrace::Query::Intersect) {
    const std::vector<RTCRayHit> pristine = lay_out<1, RTCRayHit>(rays, true);
    std::vector<RTCRayHit> items(pristine.size());
    return best_pass(pristine, items, runs, how.coherent, grain, threads, min_seconds,
                     [&](RTCIntersectContext& ctx, size_t run) {
                       rtcIntersect1M(scene, &ctx, &items[run * kStreamRun], length(run),
                                      sizeof(RTCRayHit));
                     });
  }
  const std::vector<RTCRay> pristine = lay_out<1, RTCRay>(rays, false);
  std::vector<RTCRay> items(pristine.size());
  return best_pass(pristine, items, runs, how.coherent, grain, threads, min_seconds,
                   [&](RTCIntersectContext& ctx, size_t run) {
                     rtcOccluded1M(scene, &ctx, &items[run * kStreamRun], length(run),
                                   sizeof(RTCRay));
                   });
}

}  // namespace

double World::time_raw_trace(const std::vector<Ray>& rays, const RawTrace& how, int threads,
                             double min_seconds) const {
  if (rays.empty()) return 0;
  RTCScene scene = impl_->top;
  if (how.stream) return time_stream(scene, rays, how, threads, min_seconds);
  switch (how.width) {
    case 1:
      return time_packets<1>(scene, rays, how, threads, min_seconds);
    case 4:
      return time_packets<4>(scene, rays, how, threads, min_seconds);
    case 8:
      return time_packets<8>(scene, rays, how, threads, min_seconds);
    case 16:
      return time_packets<16>(scene, rays, how, threads, min_seconds);
  }
  throw std::invalid_argument("World::time_raw_trace: width must be 1, 4, 8 or 16");
}

void World::occluded_many(const Ray* rays, size_t count, unsigned char* blocked) const {
  bool b[8];
  for (size_t first = 0; first < count; first += 8) {
    const int n = static_cast<int>(std::min<size_t>(8, count - first));
    occluded8(rays + first, n, b);
    for (int i = 0; i < n; ++i) blocked[first + i] = b[i];
  }
}

std::string World::embree_version() const {
  return RTC_VERSION_STRING;
}
std::string World::isa() const {
  return impl_->isa;
}

}  // namespace wingbeat::render
