#include "geometry/body_mesh.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

#include "geometry/airfoil.h"
#include "geometry/loft.h"

namespace wingbeat::geometry {
namespace {

using motion::index;
using motion::Part;

constexpr int kBodyRings = 20, kBodySegments = 18;
constexpr int kHeadRings = 12, kHeadSegments = 16;
constexpr int kBeakRings = 7, kBeakSegments = 10;
constexpr int kTailStations = 8, kTailNodes = 7;

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

// Ring positions packed towards both ends, where a rounded end curves fastest.
float end_packed(int k, int count) {
  return 0.5f * (1 - std::cos(std::numbers::pi_v<float> * static_cast<float>(k) /
                              static_cast<float>(count + 1)));
}

}  // namespace

glm::vec2 BodyShape::radii(float z) const {
  if (z <= z_back || z >= z_front) return {0, 0};
  // A bird's body is fullest at the breast and shoulders and stays so under
  // the wing roots; behind them it tapers to the tail, narrowing in width
  // sooner than in depth. The front is blunt, down to the neck.
  if (z < z_full_back) {
    const float d = (z_full_back - z) / (z_full_back - z_back);
    return {half_width * std::sqrt(std::max(0.0f, 1 - std::pow(d, 2.2f))),
            half_height * std::sqrt(std::max(0.0f, 1 - std::pow(d, 4.0f)))};
  }
  if (z <= z_full_front) return {half_width, half_height};
  const float d = (z - z_full_front) / (z_front - z_full_front);
  const float r = std::sqrt(std::max(0.0f, 1 - std::pow(d, 2.5f)));
  return {half_width * r, half_height * r};
}

BodyShape body_shape(const motion::Rig& rig, float root_le_z, float root_te_z) {
  const float L = static_cast<float>(rig.body_length);
  const float R = static_cast<float>(rig.body_radius);
  const float shoulder = static_cast<float>(rig.pivot[index(Part::LeftArm1)].z);
  BodyShape s;
  // Full girth around the shoulders, as far fore and aft as the wing root's
  // leading and trailing edges need to stay buried at every flap angle (a
  // broad wing widens it), then blunt to the neck and a long taper to the tail.
  s.z_full_back = std::min(shoulder, root_te_z + 0.25f * L);
  s.z_full_front = std::max(shoulder, root_le_z - 0.12f * L);
  s.z_back = std::min(static_cast<float>(rig.pivot[index(Part::Tail)].z) - 0.1f * L,
                      s.z_full_back - 0.46f * L);
  s.z_front = std::max(static_cast<float>(rig.pivot[index(Part::Head)].z) + 0.07f * L,
                       s.z_full_front + 0.29f * L);
  s.half_width = R;
  s.half_height = 1.12f * R;
  // Raised so that the shoulders, high on the sides, have body above them to
  // hide the wing roots in at the top of the stroke.
  s.centre_y = 0.15f * R;
  s.squareness = 2.4f;  // broad-backed
  return s;
}

MeshBuilder build_body(const BodyShape& shape) {
  std::vector<TubeRing> rings;
  for (int k = 1; k <= kBodyRings; ++k) {
    const float t = end_packed(k, kBodyRings);
    const float z = shape.z_back + t * (shape.z_front - shape.z_back);
    const glm::vec2 r = shape.radii(z);
    rings.push_back({{0, shape.centre_y, z}, r.x, r.y, shape.squareness, t});
  }
  MeshBuilder b;
  add_tube(b, rings, {0, shape.centre_y, shape.z_back}, {0, shape.centre_y, shape.z_front},
           kBodySegments);
  return b;
}

HeadShape head_shape(const BirdLook& look, const motion::Rig& rig) {
  const float L = static_cast<float>(rig.body_length);
  const float R = static_cast<float>(rig.body_radius);
  HeadShape h;
  h.radius = look.head_radius * R;
  h.centre = {0, 0.3f * h.radius, 0.05f * L + 0.4f * h.radius};
  h.eye = h.centre + h.radius * glm::normalize(glm::vec3(0.75f, 0.35f, 0.55f));
  return h;
}

MeshBuilder build_head(const BirdLook& look, const motion::Rig& rig, const HeadShape& head) {
  const float L = static_cast<float>(rig.body_length);
  const float R = static_cast<float>(rig.body_radius);
  MeshBuilder b;

  // Neck from deep inside the body's front, swelling into the round crown.
  const float z0 = -0.12f * L, z1 = head.centre.z + head.radius;
  const float neck = 0.55f * R;
  const float back_round = 0.25f * neck;
  std::vector<TubeRing> rings;
  for (int k = 1; k <= kHeadRings; ++k) {
    const float t = end_packed(k, kHeadRings);
    const float z = z0 + t * (z1 - z0);
    float r;
    if (z < head.centre.z) {
      const float back = std::sqrt(std::min(1.0f, (z - z0) / back_round));
      r = back * (neck + (head.radius - neck) * smoothstep(z0 + back_round, head.centre.z, z));
    } else {
      const float d = (z - head.centre.z) / head.radius;
      r = head.radius * std::sqrt(std::max(0.0f, 1 - d * d));
    }
    const float y = head.centre.y * smoothstep(z0, head.centre.z, z);
    rings.push_back({{0, y, z}, r, 1.06f * r, 2, t});
  }
  add_tube(b, rings, {0, 0, z0}, {0, head.centre.y, z1}, kHeadSegments);

  // Beak: a cone from inside the crown, a little below the eyes, drooping to
  // a hook at the tip for gulls and raptors.
  b.current_surface = 1;
  const float depth = look.beak_depth * head.radius;
  const float length = look.beak_length * L;
  const float zb0 = head.centre.z + 0.45f * head.radius;
  const float zb1 = head.centre.z + head.radius + length;
  const float yb0 = head.centre.y - 0.3f * head.radius;
  std::vector<TubeRing> beak;
  for (int k = 0; k < kBeakRings; ++k) {
    const float s = static_cast<float>(k) / kBeakRings;
    const float ry = depth * std::pow(1 - std::pow(s, 1.8f), 0.75f);  // stout, then pointed
    const float y = yb0 - look.beak_hook * length * s * s * s - 0.15f * depth * s;
    beak.push_back({{0, y, zb0 + s * (zb1 - zb0)}, 0.8f * ry, ry, 2, s});
  }
  const float y_tip = yb0 - look.beak_hook * length - 0.15f * depth;
  add_tube(b, beak, {0, yb0, zb0 - 0.4f * depth}, {0, y_tip, zb1}, kBeakSegments);
  return b;
}

MeshBuilder build_tail(const BirdLook& look, const motion::Rig& rig, float spread) {
  const float L = static_cast<float>(rig.body_length);
  const float R = static_cast<float>(rig.body_radius);
  const float z_root = 0.06f * L;
  const float length = look.tail_length * L + z_root;
  const float thick = 0.16f * R;
  const std::vector<float> nodes = chord_nodes(kTailNodes);
  std::vector<SlabRing> rings;
  SlabSection sec;
  for (int k = 0; k <= kTailStations; ++k) {
    const float s = static_cast<float>(k) / kTailStations;
    const float w = R * (look.tail_root_width +
                         (look.tail_tip_width - look.tail_root_width) * std::pow(s, 0.8f));
    // Thick at the rump, thin at the feather tips, where a round cap closes
    // it (the root end is inside the body).
    const float h = thick * (0.15f + 0.85f * std::pow(1 - s, 0.7f));
    sec = SlabSection{};
    sec.span_dir = {0, 0, -1};  // the slab runs backward; nodes run +x to −x
    for (const float xi : nodes) {
      const float q = 1 - 2 * xi;  // +1 at the left edge, −1 at the right
      // Centre feathers longer (rounded fan) or shorter (notched).
      const float feather = length * (1 + look.tail_round * (1 - q * q));
      const float y = -0.08f * w * q * q;  // the fan arches up along its middle
      // Fanned: turned about the vertical through the root's centre by
      // q·spread, the left edge (q = +1) towards +x.
      const float c = std::cos(q * spread), sn = std::sin(q * spread);
      const float rx = w * q, rz = -s * feather;
      sec.mid.push_back({rx * c - rz * sn, y, z_root + rx * sn + rz * c});
      // Edges a little blunt, so their smooth normals point outward.
      sec.half.push_back(h * (0.1f + 0.9f * std::sqrt(std::max(0.0f, 1 - q * q))));
      sec.uv.push_back({s, xi});
    }
    if (k == 0) add_cap(rings, sec, -1);
    rings.push_back(slab_ring(sec));
  }
  add_cap(rings, sec, +1);
  MeshBuilder b;
  add_slab(b, rings);
  return b;
}

}  // namespace wingbeat::geometry
