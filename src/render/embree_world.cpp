// The one file that speaks Embree (as Mitsuba keeps scene_embree.inl): the
// device, one prototype scene per bird-part mesh, one instance per part of
// each bird in a dynamic top-level scene, and the routes as Bézier curves.
#include <embree3/rtcore.h>

#include <cmath>
#include <glm/geometric.hpp>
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
      return m * m * m * b[s] + 3 * t * m * m * b[s + 1] + 3 * t * t * m * b[s + 2] + t * t * t * b[s + 3];
    };
    auto d = [&](float t) {
      const float m = 1 - t;
      return 3.0f * (m * m * (b[s + 1] - b[s]) + 2 * t * m * (b[s + 2] - b[s + 1]) + t * t * (b[s + 3] - b[s + 2]));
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

struct World::Impl {
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  std::string isa;
  int time_steps = 1;

  struct Prototype {
    RTCScene scene = nullptr;
    const geometry::Mesh* mesh = nullptr;
    geometry::Material material;
  };
  std::vector<Prototype> prototypes;

  struct Instance {
    RTCGeometry geometry = nullptr;
    int bird = 0, part = 0, prototype = 0;
  };
  std::vector<Instance> instances;  // geometry ID = index (bird * 7 + part)

  struct Curve {
    glm::vec3 color;
    SurfaceHit::Kind kind;
  };
  std::map<unsigned, Curve> curves;  // geometry ID → route drawing

  ~Impl() {
    for (Instance& i : instances) rtcReleaseGeometry(i.geometry);
    for (Prototype& p : prototypes) rtcReleaseScene(p.scene);
    if (top) rtcReleaseScene(top);
    if (device) rtcReleaseDevice(device);
  }

  RTCScene build_prototype(const geometry::Mesh& mesh) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
    for (size_t i = 0; i < mesh.positions.size(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh.positions[i][k];
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangles.size()));
    for (size_t i = 0; i < mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) idx[3 * i + k] = mesh.triangles[i][k];
    rtcCommitGeometry(g);
    RTCScene s = rtcNewScene(device);
    rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
    rtcAttachGeometry(s, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(s);
    check(device, "building a bird-part prototype");
    return s;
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
      hit.albedo = w * p.mesh->colors[tri.x] + u * p.mesh->colors[tri.y] + v * p.mesh->colors[tri.z];
      hit.specular = p.material.specular;
      hit.roughness = p.material.roughness;
      // Normals come back in the prototype's space: rotate them by the
      // instance's transform at this ray's time (rigid, so no inverse needed).
      float m[12];
      rtcGetGeometryTransform(in.geometry, ray.time, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m);
      auto rotate = [&](glm::vec3 n) {
        return glm::vec3(m[0] * n.x + m[3] * n.y + m[6] * n.z, m[1] * n.x + m[4] * n.y + m[7] * n.z,
                         m[2] * n.x + m[5] * n.y + m[8] * n.z);
      };
      ng = rotate(ng);
      ns = rotate(ns);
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
  w.top = rtcNewScene(w.device);
  rtcSetSceneFlags(w.top, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(w.top, RTC_BUILD_QUALITY_LOW);

  // Prototypes are shared: birds of one species point at one model.
  std::map<const geometry::BirdModel*, int> first_prototype;
  for (const geometry::BirdModel* model : desc.birds) {
    if (first_prototype.count(model)) continue;
    first_prototype[model] = static_cast<int>(w.prototypes.size());
    for (int part = 0; part < motion::kPartCount; ++part)
      w.prototypes.push_back(
          {w.build_prototype(model->parts[part]), &model->parts[part], model->materials[part]});
  }
  for (size_t b = 0; b < desc.birds.size(); ++b) {
    for (int part = 0; part < motion::kPartCount; ++part) {
      RTCGeometry g = rtcNewGeometry(w.device, RTC_GEOMETRY_TYPE_INSTANCE);
      const int proto = first_prototype[desc.birds[b]] + part;
      rtcSetGeometryInstancedScene(g, w.prototypes[proto].scene);
      rtcSetGeometryTimeStepCount(g, static_cast<unsigned>(w.time_steps));
      const unsigned id = static_cast<unsigned>(w.instances.size());
      w.instances.push_back({g, static_cast<int>(b), part, proto});
      rtcAttachGeometryByID(w.top, g, id);
    }
  }
  const unsigned route_base = static_cast<unsigned>(w.instances.size());
  for (size_t r = 0; r < desc.routes.size(); ++r)
    w.add_route(desc.routes[r], route_base + 3 * static_cast<unsigned>(r));
  check(w.device, "creating the scene");
}

World::~World() = default;

void World::update(const std::vector<std::array<PartSteps, motion::kPartCount>>& poses) {
  Impl& w = *impl_;
  if (poses.size() * motion::kPartCount != w.instances.size())
    throw std::logic_error("World::update: pose count does not match the birds");
  for (Impl::Instance& in : w.instances) {
    const PartSteps& steps = poses[in.bird][in.part];
    for (int s = 0; s < w.time_steps; ++s) {
      const motion::RigidTransform& t = steps[std::min<size_t>(s, steps.size() - 1)];
      // Rotation as a quaternion, so that a wing turning fast between time
      // steps is interpolated on the sphere and does not shrink.
      RTCQuaternionDecomposition q;
      rtcInitQuaternionDecomposition(&q);
      q.quaternion_r = static_cast<float>(t.rotation.w);
      q.quaternion_i = static_cast<float>(t.rotation.x);
      q.quaternion_j = static_cast<float>(t.rotation.y);
      q.quaternion_k = static_cast<float>(t.rotation.z);
      q.translation_x = static_cast<float>(t.translation.x);
      q.translation_y = static_cast<float>(t.translation.y);
      q.translation_z = static_cast<float>(t.translation.z);
      rtcSetGeometryTransformQuaternion(in.geometry, static_cast<unsigned>(s), &q);
    }
    rtcCommitGeometry(in.geometry);
  }
  rtcCommitScene(w.top);
  check(w.device, "updating the bird instances");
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

std::string World::embree_version() const { return RTC_VERSION_STRING; }
std::string World::isa() const { return impl_->isa; }

}  // namespace wingbeat::render
