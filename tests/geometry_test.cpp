// Procedural bird meshes (src/geometry): well-formed, mirrored, to the
// species' measurements, and crack-free at the joints.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <map>
#include <numbers>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "geometry/bird_mesh.h"
#include "motion/species.h"
#include "motion/takeoff_landing.h"
#include "motion/wingbeat.h"

namespace {

using wingbeat::geometry::BirdModel;
using wingbeat::geometry::build_bird;
using wingbeat::geometry::Mesh;
using wingbeat::motion::index;
using wingbeat::motion::Part;
using wingbeat::motion::Species;

constexpr double kDeg = std::numbers::pi / 180;

// The presets, then custom birds at the edges of what a scene may ask for: a
// very broad wing on a buzzard, a tiny sparrow, a long narrow gull.
const std::vector<Species>& birds() {
  static const std::vector<Species> all = [] {
    using wingbeat::motion::custom_species;
    using wingbeat::motion::find_species;
    std::vector<Species> v(wingbeat::motion::species_presets().begin(),
                           wingbeat::motion::species_presets().end());
    v.push_back(custom_species(*find_species("buzzard"), 2.0, 1.8, 4.5));
    v.push_back(custom_species(*find_species("sparrow"), 0.01, 0.12, 4.5));
    v.push_back(custom_species(*find_species("gull"), 2.0, 2.0, 12));
    return v;
  }();
  return all;
}

const std::vector<BirdModel>& models() {
  static const std::vector<BirdModel> all = [] {
    std::vector<BirdModel> v;
    for (const Species& s : birds()) v.push_back(build_bird(s));
    return v;
  }();
  return all;
}

const Species& preset(std::string_view name) {
  const Species* s = wingbeat::motion::find_species(name);
  EXPECT_NE(s, nullptr) << name;
  return *s;
}

const BirdModel& model_of(std::string_view name) {
  const auto presets = wingbeat::motion::species_presets();
  for (size_t i = 0; i < presets.size(); ++i)
    if (presets[i].name == name) return models()[i];
  ADD_FAILURE() << "no preset " << name;
  return models()[0];
}

double luminance(const glm::vec3& c) {
  return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
}

glm::dvec3 corner(const Mesh& m, const glm::uvec3& t, int k) {
  return m.positions[t[k]];
}

double triangle_area(const Mesh& m, const glm::uvec3& t) {
  return 0.5 * glm::length(glm::cross(corner(m, t, 1) - corner(m, t, 0),
                                      corner(m, t, 2) - corner(m, t, 0)));
}

// Möller–Trumbore; distance along the ray, or < 0 if missed.
double ray_hit(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a, const glm::dvec3& b,
               const glm::dvec3& c) {
  const glm::dvec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
  const double det = glm::dot(e1, p);
  if (std::abs(det) < 1e-20) return -1;
  const glm::dvec3 s = o - a;
  const double u = glm::dot(s, p) / det;
  if (u < 0 || u > 1) return -1;
  const glm::dvec3 q = glm::cross(s, e1);
  const double v = glm::dot(d, q) / det;
  if (v < 0 || u + v > 1) return -1;
  return glm::dot(e2, q) / det;
}

std::vector<double> ray_hits(const Mesh& m, const glm::dvec3& o, const glm::dvec3& d) {
  std::vector<double> hits;
  for (const glm::uvec3& t : m.triangles) {
    const double h = ray_hit(o, d, corner(m, t, 0), corner(m, t, 1), corner(m, t, 2));
    if (h > 0) hits.push_back(h);
  }
  std::sort(hits.begin(), hits.end());
  return hits;
}

// Inside a closed mesh: an odd number of crossings along a direction chosen
// not to line up with any of the generators' axes.
bool inside(const Mesh& m, const glm::dvec3& p) {
  return ray_hits(m, p, glm::normalize(glm::dvec3(0.137, 0.981, 0.213))).size() % 2 == 1;
}

// Number of connected components among the triangles that pass `keep`.
template <typename Keep>
int components(const Mesh& m, Keep keep) {
  std::vector<int> parent(m.positions.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::set<int> used;
  for (const glm::uvec3& t : m.triangles) {
    if (!keep(t)) continue;
    for (int k = 0; k < 3; ++k) used.insert(static_cast<int>(t[k]));
    parent[find(static_cast<int>(t.y))] = find(static_cast<int>(t.x));
    parent[find(static_cast<int>(t.z))] = find(static_cast<int>(t.x));
  }
  std::set<int> roots;
  for (int v : used) roots.insert(find(v));
  return static_cast<int>(roots.size());
}

// The left wing's two parts in the body frame, posed by the rig chain.
struct WingInBody {
  std::vector<glm::dvec3> arm1, arm2;
};
WingInBody pose_left_wing(const BirdModel& m, const Species& s, double arm1_flap,
                          double arm2_flap) {
  using wingbeat::motion::joint_rotation;
  using wingbeat::motion::RigidTransform;
  const auto& pivot = s.rig.pivot;
  const RigidTransform t1{joint_rotation(arm1_flap, 0, true), pivot[index(Part::LeftArm1)]};
  const RigidTransform t2 =
      t1 * RigidTransform{joint_rotation(arm2_flap, 0, true), pivot[index(Part::LeftArm2)]};
  WingInBody w;
  for (const glm::vec3& p : m.parts[index(Part::LeftArm1)].positions)
    w.arm1.push_back(t1.apply(glm::dvec3(p)));
  for (const glm::vec3& p : m.parts[index(Part::LeftArm2)].positions)
    w.arm2.push_back(t2.apply(glm::dvec3(p)));
  return w;
}

class EveryBird : public ::testing::TestWithParam<int> {
 protected:
  const Species& species() const { return birds()[GetParam()]; }
  const BirdModel& model() const { return models()[GetParam()]; }
};

TEST_P(EveryBird, NormalsAreUnitLengthAndNothingIsNaN) {
  double worst = 0;
  for (const Mesh& m : model().parts) {
    ASSERT_EQ(m.normals.size(), m.positions.size());
    ASSERT_EQ(m.colors.size(), m.positions.size());
    for (size_t i = 0; i < m.positions.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        ASSERT_TRUE(std::isfinite(m.positions[i][k]));
        ASSERT_TRUE(std::isfinite(m.normals[i][k]));
        ASSERT_TRUE(std::isfinite(m.colors[i][k]));
      }
      worst = std::max(worst, std::abs(glm::length(glm::dvec3(m.normals[i])) - 1));
    }
  }
  EXPECT_LT(worst, 1e-4);
}

TEST_P(EveryBird, NoDegenerateTriangleAndEveryIndexInRange) {
  double smallest = 1e30;
  for (const Mesh& m : model().parts) {
    ASSERT_FALSE(m.triangles.empty());
    for (const glm::uvec3& t : m.triangles) {
      for (int k = 0; k < 3; ++k) ASSERT_LT(t[k], m.positions.size());
      smallest = std::min(smallest, triangle_area(m, t));
    }
  }
  EXPECT_GT(smallest, 1e-12);
}

TEST_P(EveryBird, NormalsPointOutward) {
  // Corner normals agree with the side each triangle's winding faces, except
  // on hair-thin strips (a wing's blunt trailing edge, where a smooth normal
  // is the average of the two surfaces it joins): < 0.1 % of each part's area.
  for (Part part : wingbeat::motion::kParts) {
    const Mesh& m = model().parts[index(part)];
    double total = 0, against = 0;
    for (const glm::uvec3& t : m.triangles) {
      const glm::dvec3 face =
          glm::cross(corner(m, t, 1) - corner(m, t, 0), corner(m, t, 2) - corner(m, t, 0));
      const glm::dvec3 shade = glm::dvec3(m.normals[t.x] + m.normals[t.y] + m.normals[t.z]);
      total += glm::length(face);
      if (glm::dot(face, shade) <= 0) against += glm::length(face);
    }
    EXPECT_LT(against / total, 1e-3) << part_name(part);
  }
}

TEST_P(EveryBird, EveryPartIsClosedAndWoundOutward) {
  for (Part part : wingbeat::motion::kParts) {
    const Mesh& m = model().parts[index(part)];
    // Closed and consistently wound: each directed edge once, and its reverse once.
    std::map<std::pair<unsigned, unsigned>, int> edges;
    for (const glm::uvec3& t : m.triangles)
      for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
    int open = 0;
    for (const auto& [e, n] : edges)
      if (n != 1 || edges.count({e.second, e.first}) == 0 || edges.at({e.second, e.first}) != 1)
        ++open;
    EXPECT_EQ(open, 0) << part_name(part);
    double volume = 0;  // divergence theorem: positive when faces point out
    for (const glm::uvec3& t : m.triangles)
      volume += glm::dot(corner(m, t, 0), glm::cross(corner(m, t, 1), corner(m, t, 2))) / 6;
    EXPECT_GT(volume, 0) << part_name(part);
  }
}

TEST_P(EveryBird, RightWingMirrorsLeftExactly) {
  for (auto [left, right] :
       {std::pair{Part::LeftArm1, Part::RightArm1}, std::pair{Part::LeftArm2, Part::RightArm2}}) {
    const Mesh& l = model().parts[index(left)];
    const Mesh& r = model().parts[index(right)];
    ASSERT_EQ(l.positions.size(), r.positions.size());
    ASSERT_EQ(l.triangles.size(), r.triangles.size());
    int mismatches = 0;
    for (size_t i = 0; i < l.positions.size(); ++i) {
      const glm::vec3 p = l.positions[i], n = l.normals[i];
      if (r.positions[i] != glm::vec3(-p.x, p.y, p.z)) ++mismatches;
      if (r.normals[i] != glm::vec3(-n.x, n.y, n.z)) ++mismatches;
      if (r.colors[i] != l.colors[i]) ++mismatches;
    }
    for (size_t i = 0; i < l.triangles.size(); ++i) {
      const glm::uvec3 t = l.triangles[i];
      if (r.triangles[i] != glm::uvec3(t.x, t.z, t.y)) ++mismatches;
    }
    EXPECT_EQ(mismatches, 0);
  }
}

TEST_P(EveryBird, AssembledSpanMatchesSpecies) {
  // Arms flat, right wing the mirror image: tip to tip through the rig chain.
  const WingInBody w = pose_left_wing(model(), species(), 0, 0);
  double tip = 0;
  for (const glm::dvec3& p : w.arm2) tip = std::max(tip, p.x);
  const double span = 2 * tip;
  EXPECT_NEAR(span / species().span_m, 1.0, 0.03) << "span " << span;
}

TEST_P(EveryBird, AspectRatioNearSpecies) {
  // span² / projected area of both wings plus the body strip between the
  // shoulders, at the shoulder's chord. Area by point sampling the top view.
  const Species& s = species();
  const WingInBody w = pose_left_wing(model(), s, 0, 0);
  const double shoulder = s.rig.pivot[index(Part::LeftArm1)].x;
  const Mesh& a1 = model().parts[index(Part::LeftArm1)];
  const Mesh& a2 = model().parts[index(Part::LeftArm2)];
  double z0 = 1e30, z1 = -1e30, x1 = 0;
  for (const auto* part : {&w.arm1, &w.arm2})
    for (const glm::dvec3& p : *part) {
      z0 = std::min(z0, p.z);
      z1 = std::max(z1, p.z);
      x1 = std::max(x1, p.x);
    }
  const int nx = 1200, nz = 300;
  const double dx = (x1 - shoulder) / nx, dz = (z1 - z0) / nz;
  std::vector<char> covered(nx * nz, 0);
  auto splat = [&](const Mesh& m, const std::vector<glm::dvec3>& posed) {
    for (const glm::uvec3& t : m.triangles) {
      const glm::dvec3 a = posed[t.x], b = posed[t.y], c = posed[t.z];
      const double area = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
      if (std::abs(area) < 1e-14) continue;
      const int i0 = std::max(0, static_cast<int>((std::min({a.x, b.x, c.x}) - shoulder) / dx));
      const int i1 =
          std::min(nx - 1, static_cast<int>((std::max({a.x, b.x, c.x}) - shoulder) / dx));
      const int k0 = std::max(0, static_cast<int>((std::min({a.z, b.z, c.z}) - z0) / dz));
      const int k1 = std::min(nz - 1, static_cast<int>((std::max({a.z, b.z, c.z}) - z0) / dz));
      for (int i = i0; i <= i1; ++i)
        for (int k = k0; k <= k1; ++k) {
          const double px = shoulder + (i + 0.5) * dx, pz = z0 + (k + 0.5) * dz;
          const double u = ((b.x - px) * (c.z - pz) - (c.x - px) * (b.z - pz)) / area;
          const double v = ((c.x - px) * (a.z - pz) - (a.x - px) * (c.z - pz)) / area;
          if (u >= 0 && v >= 0 && u + v <= 1) covered[i * nz + k] = 1;
        }
    }
  };
  splat(a1, w.arm1);
  splat(a2, w.arm2);
  const double wing = static_cast<double>(std::count(covered.begin(), covered.end(), 1)) * dx * dz;
  double c0 = 1e30, c1 = -1e30;  // the shoulder's chord: arm1's section at its pivot
  for (const glm::vec3& p : a1.positions)
    if (std::abs(p.x) < 1e-7) {
      c0 = std::min(c0, static_cast<double>(p.z));
      c1 = std::max(c1, static_cast<double>(p.z));
    }
  const double area = 2 * wing + 2 * shoulder * (c1 - c0);
  const double ar = s.span_m * s.span_m / area;
  EXPECT_NEAR(ar / s.aspect_ratio, 1.0, 0.35) << "aspect ratio " << ar;
}

TEST_P(EveryBird, WingSectionsHaveThickness) {
  // At stations along each left arm, some vertical line crosses a top and a
  // bottom surface that are apart; every line that hits crosses an even number.
  for (Part part : {Part::LeftArm1, Part::LeftArm2}) {
    const Mesh& m = model().parts[index(part)];
    double x_max = 0, z0 = 1e30, z1 = -1e30;
    for (const glm::vec3& p : m.positions) {
      x_max = std::max(x_max, static_cast<double>(p.x));
      z0 = std::min(z0, static_cast<double>(p.z));
      z1 = std::max(z1, static_cast<double>(p.z));
    }
    for (int i = 0; i < 20; ++i) {
      const double x = x_max * (0.02 + 0.93 * i / 19.0);
      double thickest = 0;
      for (int k = 0; k <= 60; ++k) {
        const glm::dvec3 o(x, -1, z0 + (z1 - z0) * (k + 0.37) / 61);
        const std::vector<double> hits = ray_hits(m, o, {0, 1, 0});
        if (hits.empty()) continue;
        EXPECT_EQ(hits.size() % 2, 0u) << part_name(part) << " x " << x;
        thickest = std::max(thickest, hits.back() - hits.front());
      }
      EXPECT_GT(thickest, 0) << part_name(part) << " at x " << x;
    }
  }
}

TEST_P(EveryBird, WingRootStaysInsideBodyAtEveryFlap) {
  // Arm1's buried root end must stay inside the body over the whole stroke
  // the motion core drives (flap −60°…+55° with the dihedral offset, ±1° sweep),
  // so the wing always grows out of the body without a gap.
  const Species& s = species();
  const Mesh& body = model().parts[index(Part::Body)];
  const Mesh& arm1 = model().parts[index(Part::LeftArm1)];
  double x_min = 1e30;
  for (const glm::vec3& p : arm1.positions) x_min = std::min(x_min, static_cast<double>(p.x));
  const glm::dvec3 shoulder = s.rig.pivot[index(Part::LeftArm1)];
  int outside = 0, checked = 0;
  for (double flap = -60; flap <= 55; flap += 5)
    for (double sweep : {-1.0, 0.0, 1.0}) {
      const glm::dquat q = wingbeat::motion::joint_rotation(flap * kDeg, sweep * kDeg, true);
      for (const glm::vec3& p : arm1.positions) {
        if (p.x > x_min + 0.5 * (-x_min)) continue;  // the buried half of the root
        ++checked;
        if (!inside(body, shoulder + q * glm::dvec3(p))) ++outside;
      }
    }
  EXPECT_GT(checked, 0);
  EXPECT_EQ(outside, 0) << "of " << checked;
}

TEST_P(EveryBird, WristCapsShareTheHingeDiscs) {
  // Arm2 begins in half discs about the wrist's hinge line (arm1's z axis
  // through the wrist), one per chord position, radius the section's
  // half-thickness there; arm1 ends on the same section and its cap encloses
  // the same discs. Flapping the hand about the hinge turns its discs onto
  // themselves, so the joint never opens.
  const Species& s = species();
  const double wrist = s.rig.arm1_length;
  const Mesh& arm1 = model().parts[index(Part::LeftArm1)];
  const Mesh& arm2 = model().parts[index(Part::LeftArm2)];
  std::map<float, double> r1, r2;  // chord position → the joint section's half-thickness
  for (const glm::vec3& p : arm1.positions)
    if (std::abs(p.x - wrist) < 1e-6)
      r1[p.z] = std::max(r1[p.z], std::abs(static_cast<double>(p.y)));
  for (const glm::vec3& p : arm2.positions)
    if (p.x == 0) r2[p.z] = std::max(r2[p.z], std::abs(static_cast<double>(p.y)));
  ASSERT_GT(r1.size(), 5u);
  ASSERT_EQ(r1.size(), r2.size());
  double worst = 0;
  for (const auto& [z, r] : r1) {
    ASSERT_TRUE(r2.count(z)) << "z " << z;
    worst = std::max(worst, std::abs(r - r2.at(z)));
  }
  EXPECT_LT(worst, 1e-7);
  double off_disc = 0, inside_disc = 0;
  for (const glm::vec3& p : arm2.positions)
    if (p.x < 0) off_disc = std::max(off_disc, std::abs(std::hypot(p.x, p.y) - r2[p.z]));
  for (const glm::vec3& p : arm1.positions)
    if (p.x > wrist + 1e-6)
      inside_disc = std::max(inside_disc, r1[p.z] - std::hypot(p.x - wrist, p.y));
  EXPECT_LT(off_disc, 1e-6);
  EXPECT_LT(inside_disc, 1e-6);
}

TEST_P(EveryBird, WristLeavesNoGapWhenTheHandSweeps) {
  // The motion core sweeps the hand 5° back to 2° forward (spec §3, eq. 4.5),
  // flap 0, and holds it swept forward in a landing's flare
  // (kFlareArm2Sweep). Seen from above, no line of sight passes between
  // arm1's end and the swept arm2's root anywhere along the chord.
  const Species& s = species();
  const Mesh& arm1 = model().parts[index(Part::LeftArm1)];
  const Mesh& arm2 = model().parts[index(Part::LeftArm2)];
  const glm::dvec3 wrist = s.rig.pivot[index(Part::LeftArm2)];
  double le = -1e30, te = 1e30, r = 0;
  for (const glm::vec3& p : arm2.positions)
    if (p.x == 0) {
      le = std::max(le, static_cast<double>(p.z));
      te = std::min(te, static_cast<double>(p.z));
      r = std::max(r, std::abs(static_cast<double>(p.y)));
    }
  const double chord = le - te;
  int gaps = 0;
  const double flare = wingbeat::motion::kFlareArm2Sweep / kDeg;
  for (double sweep : {-5.0, -2.5, 2.0, flare}) {
    const glm::dquat back = glm::inverse(wingbeat::motion::joint_rotation(0, sweep * kDeg, true));
    for (int k = 0; k <= 40; ++k) {
      // Not the very edges: the outline itself curves back beyond the wrist.
      const double z = te + chord * (0.03 + 0.94 * k / 40.0);
      for (int i = 0; i <= 20; ++i) {
        const glm::dvec3 o(wrist.x - 2 * r + 4 * r * i / 20.0, -1, z), up(0, 1, 0);
        if (ray_hits(arm1, o, up).empty() && ray_hits(arm2, back * (o - wrist), back * up).empty())
          ++gaps;
      }
    }
  }
  EXPECT_EQ(gaps, 0) << "the flare's hand swept " << flare << "°";
}

TEST_P(EveryBird, ColoursAreLinearAlbedo) {
  double lo = 1, hi = 0;
  for (const Mesh& m : model().parts)
    for (const glm::vec3& c : m.colors) {
      lo = std::min(
          {lo, static_cast<double>(c.r), static_cast<double>(c.g), static_cast<double>(c.b)});
      hi = std::max(
          {hi, static_cast<double>(c.r), static_cast<double>(c.g), static_cast<double>(c.b)});
    }
  EXPECT_GE(lo, 0.02);
  EXPECT_LE(hi, 0.85);
}

TEST_P(EveryBird, TriangleCountIsModest) {
  size_t n = 0;
  for (const Mesh& m : model().parts) n += m.triangles.size();
  EXPECT_LT(n, 6000u);
}

TEST_P(EveryBird, IsDeterministic) {
  const BirdModel again = build_bird(species());
  for (int i = 0; i < wingbeat::motion::kPartCount; ++i) {
    EXPECT_EQ(again.parts[i].positions, model().parts[i].positions);
    EXPECT_EQ(again.parts[i].normals, model().parts[i].normals);
    EXPECT_EQ(again.parts[i].colors, model().parts[i].colors);
    EXPECT_EQ(again.parts[i].triangles, model().parts[i].triangles);
  }
}

INSTANTIATE_TEST_SUITE_P(Birds, EveryBird, ::testing::Range(0, static_cast<int>(birds().size())),
                         [](const auto& param_info) {
                           std::string name = birds()[param_info.param].name;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// Triangles of arm2 lying wholly in its outer 15 %.
int outer_hand_components(const BirdModel& m, const Species& s) {
  const Mesh& arm2 = m.parts[index(Part::LeftArm2)];
  const float cut = static_cast<float>(0.85 * s.rig.arm2_length);
  return components(arm2, [&](const glm::uvec3& t) {
    return arm2.positions[t.x].x > cut && arm2.positions[t.y].x > cut &&
           arm2.positions[t.z].x > cut;
  });
}

TEST(BirdMesh, BuzzardHandEndsInSeparateFingers) {
  EXPECT_GE(outer_hand_components(model_of("buzzard"), preset("buzzard")), 5);
  EXPECT_LE(outer_hand_components(model_of("buzzard"), preset("buzzard")), 7);
}

TEST(BirdMesh, GullHandTipIsOnePiece) {
  EXPECT_EQ(outer_hand_components(model_of("gull"), preset("gull")), 1);
}

// Issue 17: the record's wingtip (`wingbeat motion`'s tip_l_*, tip_r_*) is
// the rig's (±arm2, 0, 0) in the hand's frame; the hand mesh's outermost
// vertex must be there, not 9 cm behind it as the gull's swept hand was.
// Hands that end in separated fingers (buzzard) fan out around it instead:
// their distance is printed, not asserted.
TEST(BirdMesh, TheHandsOutermostVertexIsTheRigsWingtip) {
  for (size_t b = 0; b < birds().size(); ++b) {
    const Species& s = birds()[b];
    const bool fingers = s.group == wingbeat::motion::WingGroup::BroadSlotted;
    for (const Part part : {Part::LeftArm2, Part::RightArm2}) {
      const Mesh& hand = models()[b].parts[index(part)];
      glm::vec3 tip(0);
      for (const glm::vec3& v : hand.positions)
        if (std::abs(v.x) > std::abs(tip.x)) tip = v;
      const double side = part == Part::LeftArm2 ? 1 : -1;
      const glm::dvec3 rig_tip(side * s.rig.arm2_length, 0, 0);
      const double span = 2 * (s.rig.arm1_length + s.rig.arm2_length);
      const double miss = glm::length(glm::dvec3(tip) - rig_tip);
      // 1 % of the span: the tip cap's outermost vertex lies on its chord a
      // few mm off the centre (a sparrow's 1.6 mm, 0.75 %); the old hands
      // missed by 4.7-8.1 % (gull 8.96 cm, 7.0 %; elliptical pigeon 5.1 %).
      if (!fingers) {
        EXPECT_LT(miss, 0.01 * span)
            << s.name << " part " << index(part) << ": the mesh's tip (" << tip.x << ", " << tip.y
            << ", " << tip.z << ") is " << miss << " m from the rig's";
      }
      if (part == Part::LeftArm2)
        std::printf("%s: the hand mesh's tip is %.4f m (%.2f %% of the span) from the rig's%s\n",
                    s.name.c_str(), miss, 100 * miss / span,
                    fingers ? " (separated fingers: not asserted)" : "");
    }
  }
}

TEST(BirdMesh, GullHasBlackWingtipsAndLightArmWings) {
  const Species& s = preset("gull");
  const BirdModel& m = model_of("gull");
  const Mesh& arm2 = m.parts[index(Part::LeftArm2)];
  double darkest_tip = 0;  // the lightest of the tip's vertices
  for (size_t i = 0; i < arm2.positions.size(); ++i)
    if (arm2.positions[i].x > 0.9 * s.rig.arm2_length)
      darkest_tip = std::max(darkest_tip, luminance(arm2.colors[i]));
  EXPECT_LT(darkest_tip, 0.1);
  double lightest_arm = 1;  // the darkest of arm1's vertices
  for (const glm::vec3& c : m.parts[index(Part::LeftArm1)].colors)
    lightest_arm = std::min(lightest_arm, luminance(c));
  EXPECT_GT(lightest_arm, 0.5);
}

TEST(BirdMesh, GullBeakIsYellowOthersDark) {
  // The beak is the head's most forward vertex.
  for (const Species& s : wingbeat::motion::species_presets()) {
    const Mesh& head = model_of(s.name).parts[index(Part::Head)];
    size_t tip = 0;
    for (size_t i = 0; i < head.positions.size(); ++i)
      if (head.positions[i].z > head.positions[tip].z) tip = i;
    const glm::vec3 c = head.colors[tip];
    if (s.name == "gull") {
      EXPECT_GT(c.r, 2 * c.b) << "yellow";
      EXPECT_GT(c.g, 2 * c.b) << "yellow";
    } else {
      EXPECT_LT(luminance(c), 0.15) << s.name;
    }
  }
}

}  // namespace
