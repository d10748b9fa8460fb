// The ray-tracing world: bird-part prototypes instanced per bird, the routes
// as curves. All Embree code lives in the embree_*.cpp files; nothing here
// exposes an Embree type.
#pragma once

#include <array>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "geometry/bird_mesh.h"
#include "geometry/prop_model.h"
#include "motion/flight.h"
#include "motion/rig.h"

namespace wingbeat::render {

struct Ray {
  glm::vec3 org{0};
  glm::vec3 dir{0, 0, 1};
  float tnear = 0;
  float tfar = 1e30f;
  float time = 0.5f;  // position inside the shutter, [0, 1]
};

// Sixteen rays laid out as Embree's RTCRay16 (checked where Embree is
// included, embree_world.cpp), so that the renderer writes its shadow rays
// four lanes per store straight into the packet rtcOccluded16 takes,
// instead of Ray structs copied into it lane by lane (3.5 % of a frame).
struct alignas(64) RayBlock {
  static constexpr int kLanes = 16;
  float org_x[kLanes], org_y[kLanes], org_z[kLanes], tnear[kLanes];
  float dir_x[kLanes], dir_y[kLanes], dir_z[kLanes], time[kLanes];
  float tfar[kLanes];
  unsigned mask[kLanes], id[kLanes], flags[kLanes];
};

// A RayBlock with room for what rtcIntersect16 finds, laid out as
// RTCRayHit16: the camera rays are written into it eight lanes per store.
struct alignas(64) HitBlock {
  RayBlock ray;
  float ng_x[RayBlock::kLanes], ng_y[RayBlock::kLanes], ng_z[RayBlock::kLanes];
  float u[RayBlock::kLanes], v[RayBlock::kLanes];
  unsigned prim[RayBlock::kLanes], geom[RayBlock::kLanes], inst[RayBlock::kLanes];
};

struct RawTrace;  // render/raw_trace.h

struct SurfaceHit {
  enum class Kind { None, Bird, Route, ControlPoint, Prop };
  Kind kind = Kind::None;
  float t = 0;
  glm::vec3 normal{0, 1, 0};  // world space, unit, facing the ray
  glm::vec3 albedo{0.5f};
  float specular = 0.04f;
  float roughness = 0.5f;
  int bird = -1;
  int part = -1;
  int prop = -1;  // index into WorldDesc::props for Kind::Prop
};

// A route drawn as in the paper's Fig. 4.3.
struct RouteCurve {
  std::vector<glm::vec3> control_points;  // 3n+1 Bézier points, as the route has them
  float radius = 0.03f;
  glm::vec3 color{0.9f, 0.25f, 0.1f};
  bool control_polygon = false;  // also the polygon and the points
};

// One part's transform at each motion-blur time step.
using PartSteps = std::vector<motion::RigidTransform>;

// Static scenery (a [[prop]]): a model placed once, for the whole clip.
struct PropPlacement {
  const geometry::PropModel* model = nullptr;  // models may be shared
  glm::dmat4 to_world{1};                      // the model's frame into the world
};

struct WorldDesc {
  std::vector<const geometry::BirdModel*> birds;  // one per bird; models may be shared
  std::vector<RouteCurve> routes;
  std::vector<PropPlacement> props;
  int time_steps = 1;  // instance transforms per shutter (1 = no motion blur)
  std::string isa;     // Embree ISA pin, "" = Embree's choice
  int threads = 0;     // Embree's own build threads, 0 = all
  // From this many birds on, each bird is one primitive of the BVH instead
  // of its 7 parts (embree_world_impl.h: a faster build, slower rays).
  std::size_t bird_primitives_from = 10000;
};

class World {
 public:
  explicit World(const WorldDesc& desc);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // poses[bird][part] holds desc.time_steps transforms evenly spaced over the
  // shutter. Only the instances change; only the top level is re-committed.
  // tail_spread[bird] (radians, optional) picks each tail's nearest fan.
  // (set_bird for every bird, then commit.)
  void update(const std::vector<std::array<PartSteps, motion::kPartCount>>& poses,
              const std::vector<double>* tail_spread = nullptr);
  // Bird `bird` at the frame's time steps: steps[s].part_to_world for step
  // s (a shorter span repeats its last pose), its tail's fan from the middle
  // step's spread. Each bird writes only its own slots, so birds may be set
  // on any threads, straight from the batch that posed them (issue 15: no
  // copy of 100 000 birds' poses between posing and the world). Then commit().
  void set_bird(int bird, std::span<const motion::Pose> steps);
  // Once every bird is set: skinned birds posed, the top level rebuilt.
  void commit();

  bool intersect(const Ray& ray, SurfaceHit& hit) const;
  bool occluded(const Ray& ray) const;

  // Coherent primary rays in packets of 8 (Embree's rtcIntersect8): hits[i]
  // for rays[i], `valid` masks lanes (count ≤ 8).
  void intersect8(const Ray* rays, int count, SurfaceHit* hits) const;
  void occluded8(const Ray* rays, int count, bool* blocked) const;
  // Any number of coherent primary rays in packets of packet_width().
  void intersect_many(const Ray* rays, int count, SurfaceHit* hits) const;
  // count ≤ 16 coherent primary rays already laid out in `block` (lane i
  // is rays[i], which shading reads back): hits[i] for lane i. The block's
  // hit half and tfar are overwritten.
  void intersect_block(HitBlock& block, const Ray* rays, int count, SurfaceHit* hits) const;
  // The same, each hit resolved with its ray read back from the block's own
  // lanes (origin, direction, time), so the caller keeps no Ray structs.
  void intersect_block(HitBlock& block, int count, SurfaceHit* hits) const;
  // The packet width the renderer traces in: 16 where Embree runs its
  // AVX-512 kernels (its fastest packets there), else 8.
  int packet_width() const;
  // Any number of shadow rays, traced in full packets; blocked[i] = 1 where
  // something lies between rays[i].tnear and tfar.
  void occluded_many(const Ray* rays, size_t count, unsigned char* blocked) const;
  // The same for `count` rays in blocks: ray i is lane i % 16 of block
  // i / 16. Each block's tfar is overwritten (−inf where blocked).
  void occluded_blocks(RayBlock* blocks, size_t count, unsigned char* blocked) const;

  std::string embree_version() const;
  std::string isa() const;  // the ISA in use ("avx2", or "avx2 (auto)")

 private:
  friend double time_raw_trace(const World& world, const std::vector<Ray>& rays,
                               const RawTrace& how, int threads, double min_seconds);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wingbeat::render
