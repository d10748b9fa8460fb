#include "geometry/wing_mesh.h"

#include <algorithm>
#include <cmath>

#include "geometry/airfoil.h"
#include "util/angles.h"

namespace wingbeat::geometry {
namespace {

constexpr int kChordNodes = 10;
constexpr int kFingerChordNodes = 5;
constexpr int kArm1Stations = 8;
constexpr int kArm2Stations = 12;
constexpr int kFingeredArm2Stations = 8;  // a hand that ends early needs fewer
constexpr int kFingerStations = 6;
// How far the inner wing runs on into the body, as a fraction of the
// shoulder's offset from the midline, and how much thinner it gets there, so
// that it stays inside the body however far the wing flaps.
constexpr float kBuriedRoot = 0.3f;
constexpr float kBuriedThinning = 0.45f;
// Hand sweep the wrist cap covers, degrees, with a little to spare.
constexpr float kSweepBack = 5.5f, kSweepForward = 2.5f;
constexpr float kDeg = util::kRadPerDegF;
// The blunt trailing edge's least half-thickness, of the wing's length.
constexpr float kTrailingEdge = 2e-4f;

SlabSection section_at(const Planform& plan, float X, float x_local,
                       const std::vector<float>& nodes) {
  const WingStation s = plan.station(X);
  Airfoil a;
  a.origin = {x_local, 0, 0};
  a.le = s.le;
  a.te = s.te;
  a.half_thickness = s.half_thickness;
  a.camber = s.camber;
  a.eta = std::clamp(X / plan.span(), 0.0f, 1.0f);
  a.min_trailing_edge = kTrailingEdge * plan.span();
  return airfoil_section(a, nodes);
}

void add_finger(MeshBuilder& b, const Planform& plan, int i) {
  const float arm1 = plan.arm1();
  const FingerLayout& f = plan.fingers();
  const float root_X = arm1 + f.root_u * plan.arm2();
  const WingStation hand = plan.station(root_X);
  const float t = plan.finger_count() > 1
                      ? static_cast<float>(i) / static_cast<float>(plan.finger_count() - 1)
                      : 0.0f;
  const float xi = f.first_xi + (f.last_xi - f.first_xi) * t;
  // The finger grows out of the hand's mean line, inside its thickness.
  const glm::vec3 root(root_X - arm1, hand.camber * 4 * xi * (1 - xi),
                       hand.le + (hand.te - hand.le) * xi);
  const float a = plan.finger_angle_deg(i) * kDeg;
  const glm::vec3 dir(std::cos(a), 0, std::sin(a));
  const float length = plan.finger_length(i);
  const float width = plan.finger_root_width();
  const std::vector<float> nodes = chord_nodes(kFingerChordNodes);
  std::vector<SlabRing> rings;
  SlabSection last;
  for (int k = 0; k <= kFingerStations; ++k) {
    // Denser towards the tip, where the outline rounds off.
    const float v = static_cast<float>(k) / kFingerStations;
    const float s = 1 - (1 - v) * (1 - v) * 0.6f - (1 - v) * 0.4f;
    const float w = width * Planform::finger_profile(s);
    Airfoil sec;
    // Fingers of a soaring bird bend up towards their tips.
    sec.origin = root + dir * (s * length) + glm::vec3(0, 0.06f * length * s * s, 0);
    sec.span_dir = dir;
    sec.chord_dir = {-std::sin(a), 0, std::cos(a)};
    sec.le = 0.35f * w;  // the shaft runs near the leading edge
    sec.te = -0.65f * w;
    sec.half_thickness = 0.07f * w * (1 - 0.5f * s);
    sec.camber = 0.05f * w;
    sec.eta = (arm1 + sec.origin.x) / plan.span();
    sec.min_trailing_edge = kTrailingEdge * plan.span();
    last = airfoil_section(sec, nodes);
    if (k == 0) add_cap(rings, last, -1, 2);
    rings.push_back(slab_ring(last));
  }
  add_cap(rings, last, +1, 2);
  b.current_surface = i + 1;
  add_slab(b, rings);
}

}  // namespace

MeshBuilder build_arm1(const Planform& plan, float shoulder_x) {
  const std::vector<float> nodes = chord_nodes(kChordNodes);
  const float arm1 = plan.arm1();
  std::vector<SlabRing> rings;
  SlabSection root = section_at(plan, 0, -kBuriedRoot * shoulder_x, nodes);
  for (float& h : root.half) h *= kBuriedThinning;
  add_cap(rings, root, -1);
  rings.push_back(slab_ring(root));
  for (int i = 0; i <= kArm1Stations; ++i) {
    const float X = arm1 * static_cast<float>(i) / kArm1Stations;
    rings.push_back(slab_ring(section_at(plan, X, X, nodes)));
  }
  // The wrist cap reaches a little past its half disc, the farther the
  // farther a node is from the hinge, to cover the hand when it sweeps: the
  // motion core (spec §3, eq. 4.5) turns it up to 5° back, which moves its
  // leading edge outward, and 2° forward, which moves its trailing edge.
  SlabSection wrist = section_at(plan, arm1, arm1, nodes);
  const WingStation w = plan.station(arm1);
  for (const float xi : nodes) {
    const float z = w.le + (w.te - w.le) * xi;  // from the hinge line
    wrist.reach.push_back(std::abs(z) * std::tan((z > 0 ? kSweepBack : kSweepForward) * kDeg));
  }
  add_cap(rings, wrist, +1);
  MeshBuilder b;
  add_slab(b, rings);
  return b;
}

MeshBuilder build_arm2(const Planform& plan) {
  const std::vector<float> nodes = chord_nodes(kChordNodes);
  const float arm1 = plan.arm1(), arm2 = plan.arm2();
  const float end = plan.hand_end();
  std::vector<SlabRing> rings;
  // The hand's root cap is the same half disc as the arm's end cap, turned
  // inward: it tucks under the arm wing's end whichever way the hand flaps.
  add_cap(rings, section_at(plan, arm1, 0, nodes), -1);
  SlabSection s;
  const int stations = plan.finger_count() > 0 ? kFingeredArm2Stations : kArm2Stations;
  for (int i = 0; i <= stations; ++i) {
    const float v = static_cast<float>(i) / static_cast<float>(stations);
    // Denser towards the tip, where the outline and the thickness change fastest.
    const float u = end * (plan.finger_count() > 0 ? v : 1 - std::pow(1 - v, 1.4f));
    s = section_at(plan, arm1 + u * arm2, u * arm2, nodes);
    rings.push_back(slab_ring(s));
  }
  add_cap(rings, s, +1);
  MeshBuilder b;
  add_slab(b, rings);
  for (int i = 0; i < plan.finger_count(); ++i) add_finger(b, plan, i);
  return b;
}

}  // namespace wingbeat::geometry
