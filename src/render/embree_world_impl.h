// World::Impl, shared by the three files that speak Embree (as Mitsuba
// keeps its backend in scene_embree.inl): embree_world.cpp builds and
// traces the scene, embree_parts.cpp is the bird parts' user geometry
// (its callbacks and motion bounds), embree_raw_trace.cpp the benchmark's
// raw tracing. Private to src/render: no header outside these includes it.
#pragma once

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <glm/gtc/quaternion.hpp>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/skin.h"
#include "render/world.h"

namespace wingbeat::render {

inline constexpr unsigned kInvalid = RTC_INVALID_GEOMETRY_ID;

// Embree's last error, if any, as an exception naming `what` it was doing.
inline void check_device(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("Embree failed while ") + what + " (error " +
                             std::to_string(static_cast<int>(e)) + ")");
}

// One lane of an Embree ray structure: element i of a packet's arrays, or
// the single ray's own field (RTCRay, RTCHit).
template <class T>
T& lane(T& field, int) {
  return field;
}
template <class T, std::size_t N>
T& lane(T (&field)[N], int i) {
  return field[i];
}

// The one copy of a Ray into Embree's ray: lane i of RTCRay4/8/16 or the
// RTCRay itself (i = 0). The id is the lane.
template <class R>
void copy_ray(R& r, int i, const Ray& ray) {
  lane(r.org_x, i) = ray.org.x, lane(r.org_y, i) = ray.org.y, lane(r.org_z, i) = ray.org.z;
  lane(r.dir_x, i) = ray.dir.x, lane(r.dir_y, i) = ray.dir.y, lane(r.dir_z, i) = ray.dir.z;
  lane(r.tnear, i) = ray.tnear, lane(r.tfar, i) = ray.tfar, lane(r.time, i) = ray.time;
  lane(r.mask, i) = ~0u, lane(r.flags, i) = 0, lane(r.id, i) = static_cast<unsigned>(i);
}

// A hit record (lane i) that says "nothing hit yet".
template <class H>
void clear_hit(H& h, int i) {
  lane(h.geomID, i) = kInvalid;
  lane(h.instID[0], i) = kInvalid;
}

// One call's worth of rays in Embree's layout by width K (1, 4, 8, 16): the
// renderer's packets (embree_world.cpp) and the bench's ways of tracing.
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
// The 4-, 8- and 16-wide calls: the same shape, the valid mask first.
template <class HitPacket, class ShadowPacket, auto kIntersect, auto kOccluded>
struct WidePacket {
  using Hit = HitPacket;
  using Shadow = ShadowPacket;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, Hit* p) {
    kIntersect(v, s, c, p);
  }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Shadow* p) {
    kOccluded(v, s, c, p);
  }
};
template <>
struct Packet<4> : WidePacket<RTCRayHit4, RTCRay4, &rtcIntersect4, &rtcOccluded4> {};
template <>
struct Packet<8> : WidePacket<RTCRayHit8, RTCRay8, &rtcIntersect8, &rtcOccluded8> {};
template <>
struct Packet<16> : WidePacket<RTCRayHit16, RTCRay16, &rtcIntersect16, &rtcOccluded16> {};

// The bird parts are primitives of a single user geometry, not Embree
// instances: Embree bounds a quaternion-interpolated instance by root-finding
// on every corner of every time segment (about 0.7 ms per part at 5 time
// steps, 5 s a frame for 1000 birds), and its motion-blur builder splits in
// time. Here a part's bound is its box over the whole shutter (the step boxes
// and the sag of the rotation arcs between them), the top level is a static
// BVH rebuilt every frame, and a part's intersector interpolates its
// transform at the ray's time exactly as Embree's instances do: rotation by
// slerp (on the sphere, so a fast wing does not shrink), translation
// linearly. The ray then goes into the part's prototype scene, built once.
//
// A flock of WorldDesc::bird_primitives_from birds or more puts each bird in the top level
// as one primitive instead of its 7 parts, bounded by the box of its parts'
// boxes: 100 000 birds are 100 000 primitives, not 700 000 (issue 15: the
// build and the bounds were a third of the update). The bird's intersector
// is then the BVH's leaf over its parts, one ray at a time, which costs more
// per ray than Embree's packet traversal of the parts: a large bird on
// screen (fig5_2: 35 % slower at 16 spp) keeps its parts in the BVH, and a
// large flock's birds are small. The choice is made once, from the number
// of birds, so no frame depends on another; both give the same hits but
// where two parts are hit at exactly one distance.
struct World::Impl {
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  std::string isa;
  int time_steps = 1;
  int threads = 0;
  int packet = 8;  // rays per packet call: 16 on AVX-512, else 8

  struct Prototype {
    RTCScene scene = nullptr;
    const geometry::Mesh* mesh = nullptr;
    geometry::Material material;
    glm::vec3 lo{0}, hi{0};        // the mesh's box in the part's frame
    glm::vec3 centre{0}, half{0};  // the same box as centre and half extent
    float radius = 0;              // farthest corner of that box from the pivot
  };
  std::vector<Prototype> prototypes;

  struct Instance {
    int bird = 0, part = 0, prototype = 0;
  };
  std::vector<Instance> instances;  // index = part_primitive(bird, part)
  // Per bird: its model and the prototypes of its tail closed and fanned
  // (geometry::BirdModel::tail_fans), which update() picks by tail spread.
  struct TailFans {
    const geometry::BirdModel* model = nullptr;
    int closed = 0, first_fan = 0;
  };
  std::vector<TailFans> tail_fans;
  RTCGeometry parts = nullptr;  // the user geometry of all birds
  unsigned parts_id = 0;

  // Per instance and time step, the part's transform in float, each
  // quaternion on the same hemisphere as the step before it.
  std::vector<glm::quat> rotation;
  std::vector<glm::vec3> translation;
  // Per instance and time segment, the slerp angle θ and 1/sin θ (θ = 0: no
  // turn), found when the parts are set, for worlds of parts in the BVH:
  // there many rays meet each part (fig5_2's frame: 7 % slower found per
  // ray). With a primitive per bird (100 000 birds) they are found where a
  // ray needs them (transform_at) and this stays empty: a frame's 2.8
  // million acos and sin cost more than the few rays that meet each part.
  std::vector<glm::vec2> slerp;
  // Per bird, its parts' boxes over the whole shutter, lane = part (lane 7
  // and the parts of a skinned bird unused: `live` says which hold one).
  struct alignas(32) PartBoxes {
    static constexpr int kLanes = 8;
    float lo_x[kLanes], lo_y[kLanes], lo_z[kLanes];
    float hi_x[kLanes], hi_y[kLanes], hi_z[kLanes];
  };
  static_assert(motion::kPartCount <= PartBoxes::kLanes);
  std::vector<PartBoxes> part_boxes;
  std::vector<unsigned char> live;  // per bird, bit p: part p has a box
  std::vector<RTCBounds> bounds;    // per bird, the box of its parts' boxes

  struct Curve {
    glm::vec3 color;
    SurfaceHit::Kind kind;
  };
  std::map<unsigned, Curve> curves;  // geometry ID → route drawing

  // Static scenery (embree_props.cpp): world-space triangles in a scene of
  // their own, built once at high quality, one instance in the top level.
  // Geometry IDs in that scene start past parts_id, so a hit's geomID tells
  // a prop (instID = the instance) from a bird part (instID = the part).
  struct PropGeometry {
    const geometry::PropPiece* piece = nullptr;
    int prop = 0;
    glm::mat3 normal_matrix{1};  // inverse transpose of the placement
  };
  std::vector<PropGeometry> prop_geometry;  // index = geometry ID − prop_first_id
  RTCScene props = nullptr;
  unsigned prop_first_id = 0;

  // Skinned user birds (embree_skins.cpp): each bird one triangle geometry
  // in the top level with a vertex buffer per shutter step (Embree's
  // multi-time-step triangles, interpolated linearly in time), posed by
  // linear blend skinning at every step of every frame. The rest mesh and
  // the index buffer are the model's, shared by every bird that flies it;
  // the posed vertices are each bird's own. Such a bird's parts stay in the
  // user geometry as empty instances (prototype −1), so part indices hold.
  struct SkinnedBird {
    const geometry::Skin* skin = nullptr;
    int bird = 0;
    RTCGeometry geometry = nullptr;
    std::vector<glm::vec3> normals;               // per step, per vertex: the posed normals
    std::vector<geometry::PartTransforms> steps;  // the frame's part transforms per step
  };
  std::vector<SkinnedBird> skinned;  // index = geometry ID − skin_first_id
  std::vector<int> skin_of_bird;     // per bird, its index in `skinned` or −1 (empty: none)
  unsigned skin_first_id = 0;

  ~Impl() {
    for (SkinnedBird& s : skinned) rtcReleaseGeometry(s.geometry);
    if (props) rtcReleaseScene(props);
    if (parts) rtcReleaseGeometry(parts);
    for (Prototype& p : prototypes) rtcReleaseScene(p.scene);
    if (top) rtcReleaseScene(top);
    if (device) rtcReleaseDevice(device);
  }

  // The part's transform (part → world) at shutter position `time` ∈ [0, 1],
  // interpolated as Embree interpolates a quaternion-decomposed instance.
  // θ and 1/sin θ of the slerp from q0 to q1 (1/sin θ unused when θ ≤ 1e-6).
  static glm::vec2 slerp_angle(const glm::quat& q0, const glm::quat& q1) {
    const float theta = std::acos(std::min(1.0f, glm::dot(q0, q1)));
    return {theta, theta > 1e-6f ? 1.0f / std::sin(theta) : 0.0f};
  }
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
    // The slerp angle θ between the steps (θ = 0: no rotation in the segment).
    const glm::vec2 angle =
        slerp.empty() ? slerp_angle(q0, q1) : slerp[static_cast<size_t>(inst) * segments + s];
    const float theta = angle.x;
    if (theta > 1e-6f) {
      const float k = angle.y;
      const float a = std::sin((1 - f) * theta) * k, b = std::sin(f * theta) * k;
      q = glm::quat(a * q0.w + b * q1.w, a * q0.x + b * q1.x, a * q0.y + b * q1.y,
                    a * q0.z + b * q1.z);
    } else {
      q = q0;
    }
    const glm::vec3& t0 = translation[base + s];
    t = t0 + (translation[base + s + 1] - t0) * f;
  }

  // The two ways the parts go into the top level (see above).
  bool bird_primitives = false;
  static void bird_bounds(const RTCBoundsFunctionArguments* args);
  static void part_bounds(const RTCBoundsFunctionArguments* args);
  static void part_intersect(const RTCIntersectFunctionNArguments* args);
  static void part_occluded(const RTCOccludedFunctionNArguments* args);

  // Bit p set: lane i of `rays` crosses part p's box of bird `bird` between
  // its tnear and tfar, entering it at enter[p].
  unsigned parts_crossed(unsigned bird, RTCRayN* rays, unsigned n, unsigned i,
                         float (&enter)[PartBoxes::kLanes]) const;

  // The part's prototype scene and the ray in the part's frame.
  const Prototype& local_ray(unsigned inst, RTCRayN* rays, unsigned n, unsigned i,
                             RTCRay& out) const;

  // Lane i of the callback's rays traced into part `inst`: true where it
  // hit (the hit then written, tfar shortened) or is blocked (tfar −∞).
  bool hit_part(unsigned inst, const RTCIntersectFunctionNArguments* args, unsigned i) const;
  bool part_blocks(unsigned inst, const RTCOccludedFunctionNArguments* args, unsigned i) const;

  static void bird_intersect(const RTCIntersectFunctionNArguments* args);

  static void bird_occluded(const RTCOccludedFunctionNArguments* args);

  // Bird `bird`'s parts' steps and shutter boxes, eight parts at a time:
  // at(part, s) is part's transform at time step s (embree_parts.cpp).
  template <class TransformAt>
  void set_parts(int bird, const TransformAt& at);
  // Bird `bird`'s box from its parts' (bit p of `boxed`: part p has one).
  void set_bird_box(int bird, unsigned boxed);
  // Bird `bird`'s parts: at(part, s) is part's transform at step s, `spread`
  // (when not NaN) its tail's fan. Skinned birds keep their steps for
  // pose_skins.
  template <class TransformAt>
  void set_bird_motion(int bird, double spread, const TransformAt& at);

  Prototype build_prototype(const geometry::Mesh& mesh, const geometry::Material& material);

  void add_route(const RouteCurve& r, unsigned id);

  // The props' scene and its instance, attached to the top level as `id`.
  void add_props(const std::vector<PropPlacement>& placements, unsigned id);
  // A hit on a prop: shading normal (world), albedo and material.
  void resolve_prop(unsigned geom, unsigned prim, float u, float v, glm::vec3& ns,
                    SurfaceHit& hit) const;

  // One triangle geometry per skinned bird of `birds`, IDs from `first_id`.
  void add_skins(const std::vector<const geometry::BirdModel*>& birds, unsigned first_id);
  // Every skinned bird posed at every step (its steps from set_bird_motion),
  // committed.
  void pose_skins();
  // A hit on a skinned bird: shading normal (world) at the ray's time, albedo.
  void resolve_skin(unsigned geom, unsigned prim, float u, float v, float time, glm::vec3& ns,
                    SurfaceHit& hit) const;
  // Up to K rays in one rtcIntersectK / rtcOccludedK packet (K = 8, 16).
  template <int K>
  void intersect_packet(const Ray* rays, int count, SurfaceHit* hits) const;
  template <int K>
  void occluded_packet(const Ray* rays, int count, unsigned char* blocked) const;
  // hits[i] from lane i of a traced packet (count lanes, ray i = rays[i]).
  template <class H>
  void resolve_hits(const H& rh, const Ray* rays, int count, SurfaceHit* hits) const;

  void resolve(unsigned geom, unsigned inst, unsigned prim, float u, float v, glm::vec3 ng,
               const Ray& ray, float t, SurfaceHit& hit) const;
};

}  // namespace wingbeat::render
