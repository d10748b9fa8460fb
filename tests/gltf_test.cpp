// The glTF export read back with tinygltf: names and hierarchy of the rig,
// the animation reproducing the motion core's forward kinematics, meshes
// shared in flocks, quaternions in one hemisphere, the route as a line.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstring>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <map>
#include <set>
#include <sstream>

#include "geometry/bird_mesh.h"
#include "geometry/skin.h"
#include "gltf/export_scene.h"
#include "gltf/gltf_file.h"
#include "gltf/import_bird.h"
#include "motion/species.h"
#include "scene/scene.h"

namespace {

using namespace wingbeat;

const char* kScene = R"(
[clip]
frames = 24
[[bird]]
name = "gull"
species = "gull"
route = [[0, 2, 0], [10, 10, 0], [20, 10, 0], [30, 2, 0]]
[[bird]]
name = "second"
species = "gull"
route = [[0, 4, 3], [10, 12, 3], [20, 12, 3], [30, 4, 3]]
[[bird]]
name = "sparrow"
species = "sparrow"
route = [[0, 2, 6], [10, 3, 6], [20, 3, 6], [30, 2, 6]]
)";

struct Exported {
  scene::SceneDesc sc;
  std::vector<motion::Flight> flights;
  std::vector<std::unique_ptr<geometry::BirdModel>> models;
  gltf::ExportDesc desc;
  tinygltf::Model model;
};

std::unique_ptr<Exported> export_scene(
    int samples_per_frame, gltf::Container container, const char* text = kScene,
    bool skinned = false, std::size_t birds_per_animation = gltf::ExportDesc::kBirdsPerAnimation) {
  auto e = std::make_unique<Exported>();
  e->sc = scene::parse_scene(text, "test.toml");
  e->desc.skinned = skinned;
  e->desc.birds_per_animation = birds_per_animation;
  for (const auto& d : e->sc.birds) e->flights.push_back(motion::plan(d, e->sc.clip));
  std::vector<int> frames;
  for (int k = 1; k <= e->sc.clip.frame_count; ++k) frames.push_back(k);
  e->desc.clip_name = e->sc.name;
  e->desc.times = gltf::sample_times(e->sc.clip, frames, samples_per_frame);
  e->desc.sun = e->sc.sun;
  std::map<std::string, geometry::BirdModel*> by_species;
  for (size_t b = 0; b < e->flights.size(); ++b) {
    const auto& sp = e->sc.birds[b].species;
    auto& m = by_species[sp.name];
    if (!m) {
      e->models.push_back(std::make_unique<geometry::BirdModel>(geometry::build_bird(sp)));
      m = e->models.back().get();
    }
    e->desc.birds.push_back({e->sc.bird_names[b], &e->flights[b], m, sp.name});
  }
  gltf::CameraTrack cam;
  for (double t : e->desc.times)
    cam.keys.push_back({glm::dvec3(t, 1, -5), gltf::camera_rotation({0, 0, 1}, {0, 1, 0})});
  e->desc.camera = cam;
  const std::vector<unsigned char> bytes = gltf::export_gltf(e->desc, container);
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  bool ok = false;
  if (container == gltf::Container::Glb)
    ok = loader.LoadBinaryFromMemory(&e->model, &err, &warn, bytes.data(),
                                     static_cast<unsigned>(bytes.size()));
  else
    ok = loader.LoadASCIIFromString(&e->model, &err, &warn,
                                    reinterpret_cast<const char*>(bytes.data()),
                                    static_cast<unsigned>(bytes.size()), "");
  EXPECT_TRUE(ok) << err;
  return e;
}

const float* floats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[static_cast<size_t>(accessor)];
  const tinygltf::BufferView& v = m.bufferViews[static_cast<size_t>(a.bufferView)];
  return reinterpret_cast<const float*>(m.buffers[static_cast<size_t>(v.buffer)].data.data() +
                                        v.byteOffset + a.byteOffset);
}

int node_named(const tinygltf::Model& m, const std::string& name) {
  for (size_t i = 0; i < m.nodes.size(); ++i)
    if (m.nodes[i].name == name) return static_cast<int>(i);
  return -1;
}

// The node's local transform at key k: its animated channels, else its rest TRS.
motion::RigidTransform local_at(const tinygltf::Model& m, int node, size_t k) {
  const tinygltf::Node& n = m.nodes[static_cast<size_t>(node)];
  motion::RigidTransform t;
  if (n.translation.size() == 3)
    t.translation = {n.translation[0], n.translation[1], n.translation[2]};
  if (n.rotation.size() == 4)
    t.rotation = glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
  for (const tinygltf::Animation& a : m.animations)
    for (const tinygltf::AnimationChannel& c : a.channels) {
      if (c.target_node != node) continue;
      if (c.target_path == "weights") continue;
      const float* v = floats(m, a.samplers[static_cast<size_t>(c.sampler)].output);
      if (c.target_path == "translation")
        t.translation = {v[3 * k], v[3 * k + 1], v[3 * k + 2]};
      else if (c.target_path == "rotation")
        t.rotation = glm::dquat(v[4 * k + 3], v[4 * k], v[4 * k + 1], v[4 * k + 2]);
    }
  return t;
}

int parent_of(const tinygltf::Model& m, int node) {
  for (size_t i = 0; i < m.nodes.size(); ++i)
    for (int c : m.nodes[i].children)
      if (c == node) return static_cast<int>(i);
  return -1;
}

motion::RigidTransform world_at(const tinygltf::Model& m, int node, size_t k) {
  motion::RigidTransform w = local_at(m, node, k);
  for (int p = parent_of(m, node); p >= 0; p = parent_of(m, p)) w = local_at(m, p, k) * w;
  return w;
}

double angle_deg(const glm::dquat& a, const glm::dquat& b) {
  const double d = std::min(1.0, std::abs(glm::dot(glm::normalize(a), glm::normalize(b))));
  return 2 * std::acos(d) * 180 / 3.14159265358979;
}

TEST(GltfExport, RigNodesAreNamedAndParentedAsSpec2) {
  const auto e = export_scene(1, gltf::Container::Glb);
  const tinygltf::Model& m = e->model;
  for (const char* bird : {"gull", "second", "sparrow"})
    for (motion::Part part : motion::kParts) {
      const std::string name = std::string(bird) + "." + std::string(motion::part_name(part));
      const int n = node_named(m, name);
      ASSERT_GE(n, 0) << name;
      const std::string parent =
          part == motion::Part::Body
              ? std::string(bird)
              : std::string(bird) + "." + std::string(motion::part_name(motion::part_parent(part)));
      EXPECT_EQ(m.nodes[static_cast<size_t>(parent_of(m, n))].name, parent) << name;
    }
}

TEST(GltfExport, AnimationReproducesEveryPartsWorldTransform) {
  for (gltf::Container c : {gltf::Container::Glb, gltf::Container::Gltf}) {
    const auto e = export_scene(1, c);
    const tinygltf::Model& m = e->model;
    ASSERT_EQ(m.animations.size(), 1u);
    EXPECT_EQ(m.animations[0].name, "test");
    double max_m = 0, max_deg = 0;
    for (size_t b = 0; b < e->flights.size(); ++b)
      for (size_t k = 0; k < e->desc.times.size(); ++k) {
        const motion::Pose p = motion::pose(e->flights[b], e->desc.times[k]);
        for (motion::Part part : motion::kParts) {
          const int n =
              node_named(m, e->sc.bird_names[b] + "." + std::string(motion::part_name(part)));
          const motion::RigidTransform w = world_at(m, n, k);
          const motion::RigidTransform& want =
              p.part_to_world[static_cast<size_t>(motion::index(part))];
          max_m = std::max(max_m, glm::length(w.translation - want.translation));
          max_deg = std::max(max_deg, angle_deg(w.rotation, want.rotation));
        }
        // The Body node's world translation is the record's x, y, z.
        const int body = node_named(m, e->sc.bird_names[b] + ".Body");
        EXPECT_LT(glm::length(world_at(m, body, k).translation - p.state.position), 1e-5);
      }
    // Float storage: a few micrometres at 30 m, well inside Blender's 1e-4 m.
    EXPECT_LT(max_m, 2e-5);
    EXPECT_LT(max_deg, 5e-3);
  }
}

// More birds than birds_per_animation: an animation per that many birds
// (the validator's duplicate-target check is quadratic in an animation's
// channels, docs/gltf.md), each bird wholly in one, the camera in the first,
// and every part's pose at every key the one-animation form's.
TEST(GltfExport, BirdsPastBirdsPerAnimationGoInTheNextAnimation) {
  const auto one = export_scene(1, gltf::Container::Glb);
  const auto split = export_scene(1, gltf::Container::Glb, kScene, false, 2);
  const tinygltf::Model& m = split->model;
  ASSERT_EQ(m.animations.size(), 2u);
  EXPECT_EQ(m.animations[0].name, "test");
  EXPECT_EQ(m.animations[1].name, "test.2");
  // The animations animating each root's nodes ("gull.LeftArm1" is gull's).
  std::map<std::string, std::set<size_t>> animations_of;
  size_t channels = 0;
  for (size_t a = 0; a < m.animations.size(); ++a)
    for (const tinygltf::AnimationChannel& c : m.animations[a].channels) {
      const std::string& node = m.nodes[static_cast<size_t>(c.target_node)].name;
      animations_of[node.substr(0, node.find('.'))].insert(a);
      ++channels;
    }
  const std::set<size_t> first{0}, second{1};
  EXPECT_EQ(animations_of["gull"], first);
  EXPECT_EQ(animations_of["second"], first);
  EXPECT_EQ(animations_of["sparrow"], second);
  EXPECT_EQ(animations_of["camera"], first);
  ASSERT_EQ(one->model.animations.size(), 1u);
  EXPECT_EQ(channels, one->model.animations[0].channels.size());
  // The same keys, only regrouped: every node's world transform the same bits.
  size_t compared = 0, differ = 0;
  for (size_t n = 0; n < m.nodes.size(); ++n) {
    const int same = node_named(one->model, m.nodes[n].name);
    ASSERT_GE(same, 0) << m.nodes[n].name;
    for (size_t k = 0; k < split->desc.times.size(); ++k) {
      const motion::RigidTransform a = world_at(m, static_cast<int>(n), k);
      const motion::RigidTransform b = world_at(one->model, same, k);
      differ += a.translation != b.translation || a.rotation != b.rotation;
      ++compared;
    }
  }
  EXPECT_GT(compared, 3u * 8 * 24);
  EXPECT_EQ(differ, 0u);
  // 0: every bird in one animation, whatever the flock's size.
  EXPECT_EQ(export_scene(1, gltf::Container::Glb, kScene, false, 0)->model.animations.size(), 1u);
}

TEST(GltfExport, WingsAreAnimatedAtEverySampleAndKeysAreLinear) {
  const auto e = export_scene(4, gltf::Container::Glb);
  const tinygltf::Model& m = e->model;
  // 24 frames, 4 samples in each of the 23 intervals, and the last frame.
  ASSERT_EQ(e->desc.times.size(), 23u * 4 + 1);
  EXPECT_NEAR(e->desc.times[1] - e->desc.times[0], 1.0 / (24 * 4), 1e-12);
  const int wing = node_named(m, "gull.LeftArm1");
  int rotation_channels = 0;
  for (const auto& c : m.animations[0].channels)
    if (c.target_node == wing && c.target_path == "rotation") {
      ++rotation_channels;
      const auto& s = m.animations[0].samplers[static_cast<size_t>(c.sampler)];
      EXPECT_EQ(s.interpolation, "LINEAR");
      EXPECT_EQ(m.accessors[static_cast<size_t>(s.input)].count, e->desc.times.size());
    }
  EXPECT_EQ(rotation_channels, 1);
}

TEST(GltfExport, QuaternionsStayInOneHemisphereKeyToKey) {
  const auto e = export_scene(1, gltf::Container::Glb);
  const tinygltf::Model& m = e->model;
  int checked = 0;
  for (const auto& c : m.animations[0].channels) {
    if (c.target_path != "rotation") continue;
    const auto& s = m.animations[0].samplers[static_cast<size_t>(c.sampler)];
    const float* q = floats(m, s.output);
    const size_t n = m.accessors[static_cast<size_t>(s.output)].count;
    for (size_t k = 1; k < n; ++k) {
      const float dot = q[4 * k] * q[4 * k - 4] + q[4 * k + 1] * q[4 * k - 3] +
                        q[4 * k + 2] * q[4 * k - 2] + q[4 * k + 3] * q[4 * k - 1];
      EXPECT_GE(dot, 0.0f) << m.nodes[static_cast<size_t>(c.target_node)].name << " key " << k;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(GltfExport, BirdsOfOneSpeciesShareTheirMeshes) {
  const auto e = export_scene(1, gltf::Container::Glb);
  const tinygltf::Model& m = e->model;
  // Two gulls and a sparrow: 7 + 7 part meshes and three routes.
  EXPECT_EQ(m.meshes.size(), 7u + 7u + 3u);
  for (motion::Part part : motion::kParts) {
    const std::string p(motion::part_name(part));
    EXPECT_EQ(m.nodes[static_cast<size_t>(node_named(m, "gull." + p))].mesh,
              m.nodes[static_cast<size_t>(node_named(m, "second." + p))].mesh);
    EXPECT_NE(m.nodes[static_cast<size_t>(node_named(m, "gull." + p))].mesh,
              m.nodes[static_cast<size_t>(node_named(m, "sparrow." + p))].mesh);
  }
}

TEST(GltfExport, RouteIsALineStripFromFirstToLastControlPoint) {
  const auto e = export_scene(1, gltf::Container::Glb);
  const tinygltf::Model& m = e->model;
  const int n = node_named(m, "gull.route");
  ASSERT_GE(n, 0);
  const tinygltf::Primitive& p =
      m.meshes[static_cast<size_t>(m.nodes[static_cast<size_t>(n)].mesh)].primitives[0];
  EXPECT_EQ(p.mode, TINYGLTF_MODE_LINE_STRIP);
  const int pos = p.attributes.at("POSITION");
  const float* v = floats(m, pos);
  const size_t count = m.accessors[static_cast<size_t>(pos)].count;
  EXPECT_GE(count, 40u);
  EXPECT_NEAR(glm::length(glm::vec3(v[0], v[1], v[2]) - glm::vec3(0, 2, 0)), 0, 1e-6);
  const float* last = v + 3 * (count - 1);
  EXPECT_NEAR(glm::length(glm::vec3(last[0], last[1], last[2]) - glm::vec3(30, 2, 0)), 0, 1e-5);
}

TEST(GltfExport, CameraAndSunAreThere) {
  const auto e = export_scene(1, gltf::Container::Glb);
  const tinygltf::Model& m = e->model;
  ASSERT_EQ(m.cameras.size(), 1u);
  EXPECT_EQ(m.cameras[0].type, "perspective");
  const int cam = node_named(m, "camera");
  ASSERT_GE(cam, 0);
  // The test's camera moves along +x one metre per second.
  EXPECT_NEAR(world_at(m, cam, 12).translation.x, e->desc.times[12], 1e-6);
  // It looks along +Z: its local −Z maps to world +Z.
  const glm::dvec3 look = world_at(m, cam, 0).rotation * glm::dvec3(0, 0, -1);
  EXPECT_NEAR(look.z, 1.0, 1e-6);
  ASSERT_EQ(m.lights.size(), 1u);
  EXPECT_EQ(m.lights[0].type, "directional");
  const int sun = node_named(m, "sun");
  const glm::dvec3 shine = world_at(m, sun, 0).rotation * glm::dvec3(0, 0, -1);
  EXPECT_NEAR(glm::dot(shine, -e->sc.sun.direction()), 1.0, 1e-6);
}

// A pigeon landing (issue 14): its tail fans from 20.8° at cruise to 50° in
// the flare.
const char* kLanding = R"(
[clip]
fps = 24
[[bird]]
name = "pigeon"
species = "pigeon"
speed = 7
landing = true
waypoints = [[-5, 2.8, -3], [0, 2.2, -4], [4, 1.8, -3], [6, 1.66, -2]]
)";

// A sparse SCALAR accessor's values (tinygltf leaves them to the reader).
std::vector<float> sparse_floats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[static_cast<size_t>(accessor)];
  std::vector<float> v(a.count, 0.0f);
  EXPECT_TRUE(a.sparse.isSparse);
  EXPECT_EQ(a.sparse.indices.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
  const auto at = [&](int view, int offset, size_t k) {
    const tinygltf::BufferView& bv = m.bufferViews[static_cast<size_t>(view)];
    return m.buffers[static_cast<size_t>(bv.buffer)].data.data() + bv.byteOffset +
           static_cast<size_t>(offset) + 4 * k;
  };
  for (size_t k = 0; k < static_cast<size_t>(a.sparse.count); ++k) {
    unsigned i = 0;
    std::memcpy(&i, at(a.sparse.indices.bufferView, a.sparse.indices.byteOffset, k), 4);
    std::memcpy(&v.at(i), at(a.sparse.values.bufferView, a.sparse.values.byteOffset, k), 4);
  }
  return v;
}

// The tail's fans are its mesh's morph targets: closed + target k is fan k,
// vertex for vertex, and at every key the weights pick the fan the renderer
// draws for the pose's tail spread (weight 1 on it, 0 on the others).
void expect_fan_as_renderer(const Exported& e, int mesh_node, const tinygltf::Primitive& tail) {
  const tinygltf::Model& m = e.model;
  const geometry::BirdModel& model = *e.desc.birds[0].model;
  const geometry::Mesh& closed = model.parts[2];
  ASSERT_EQ(tail.targets.size(), model.tail_fans.size());
  ASSERT_EQ(model.tail_fans.size(), 20u);
  const float* base = floats(m, tail.attributes.at("POSITION"));
  glm::vec3 shift(0);  // the skinned form's tail sits at its bind pivot
  if (e.desc.skinned) shift = glm::vec3(base[0], base[1], base[2]) - closed.positions[0];
  double worst = 0, widest = 0;
  for (size_t k = 0; k < tail.targets.size(); ++k) {
    const float* d = floats(m, tail.targets[k].at("POSITION"));
    for (size_t v = 0; v < closed.positions.size(); ++v) {
      const glm::vec3 p(base[3 * v] + d[3 * v], base[3 * v + 1] + d[3 * v + 1],
                        base[3 * v + 2] + d[3 * v + 2]);
      worst = std::max(worst, double(glm::length(p - shift - model.tail_fans[k].positions[v])));
      widest =
          std::max(widest, double(glm::length(glm::vec3(d[3 * v], d[3 * v + 1], d[3 * v + 2]))));
    }
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(widest, 0.03);  // the 50° fan moves the outer feathers' tips by centimetres
  std::vector<float> w;
  for (const tinygltf::AnimationChannel& c : m.animations[0].channels)
    if (c.target_node == mesh_node && c.target_path == "weights")
      w = sparse_floats(m, m.animations[0].samplers[static_cast<size_t>(c.sampler)].output);
  const size_t n = tail.targets.size();
  ASSERT_EQ(w.size(), e.desc.times.size() * n);
  int widest_fan = -1, narrowest_fan = 99;
  for (size_t key = 0; key < e.desc.times.size(); ++key) {
    const double spread = motion::pose(e.flights[0], e.desc.times[key]).state.tail_spread;
    const int fan = geometry::tail_fan_index(model, spread);
    widest_fan = std::max(widest_fan, fan);
    narrowest_fan = std::min(narrowest_fan, fan);
    for (size_t k = 0; k < n; ++k)
      ASSERT_EQ(w[key * n + k], int(k) == fan ? 1.0f : 0.0f) << "key " << key << " target " << k;
  }
  EXPECT_EQ(widest_fan, 19);    // the flare's 50°
  EXPECT_LE(narrowest_fan, 8);  // cruise: 20.8°, fan 8
}

TEST(GltfExport, TheTailFansAsMorphTargetsWeightedAsTheRendererPicksItsFan) {
  const auto e = export_scene(1, gltf::Container::Glb, kLanding);
  const tinygltf::Model& m = e->model;
  const int tail = node_named(m, "pigeon.Tail");
  ASSERT_GE(tail, 0);
  const tinygltf::Mesh& mesh =
      m.meshes[static_cast<size_t>(m.nodes[static_cast<size_t>(tail)].mesh)];
  EXPECT_EQ(mesh.weights, std::vector<double>(20, 0.0));  // at rest the closed tail
  expect_fan_as_renderer(*e, tail, mesh.primitives[0]);
}

TEST(GltfExport, TheSkinnedFormFansItsTailPrimitiveAndNoOther) {
  const auto e = export_scene(1, gltf::Container::Glb, kLanding, true);
  const tinygltf::Model& m = e->model;
  const int node = node_named(m, "pigeon.skinned");
  ASSERT_GE(node, 0);
  const tinygltf::Mesh& mesh =
      m.meshes[static_cast<size_t>(m.nodes[static_cast<size_t>(node)].mesh)];
  ASSERT_EQ(mesh.primitives.size(), 7u);
  expect_fan_as_renderer(*e, node, mesh.primitives[2]);
  // Every primitive has the mesh's 20 targets (glTF §3.7.2.2); off the
  // tail they are accessors without data: zeros.
  for (size_t p = 0; p < 7; ++p) {
    ASSERT_EQ(mesh.primitives[p].targets.size(), 20u);
    if (p == 2) continue;
    for (const auto& target : mesh.primitives[p].targets)
      EXPECT_EQ(m.accessors[static_cast<size_t>(target.at("POSITION"))].bufferView, -1);
  }
}

}  // namespace

namespace {

// The largest angle between the straight (nlerp) interpolation of two keys
// and the motion core's own rotation midway between them: what a viewer
// playing faster than the keys shows. LeftArm1 relative to Body: the flap.
double midway_error_deg(const motion::Flight& f, const motion::Clip& clip, int n) {
  std::vector<int> frames;
  for (int k = 1; k <= clip.frame_count; ++k) frames.push_back(k);
  const std::vector<double> times = gltf::sample_times(clip, frames, n);
  const auto local = [&](double t) {
    const motion::Pose p = motion::pose(f, t);
    return glm::conjugate(p.part_to_world[0].rotation) * p.part_to_world[3].rotation;
  };
  double worst = 0;
  for (size_t k = 0; k + 1 < times.size(); ++k) {
    const glm::dquat a = local(times[k]);
    glm::dquat b = local(times[k + 1]);
    if (glm::dot(a, b) < 0) b = -b;
    const glm::dquat mid = glm::normalize(a + b);
    worst = std::max(worst, angle_deg(mid, local(0.5 * (times[k] + times[k + 1]))));
  }
  return worst;
}

TEST(GltfExport, FastWingBeatsNeedMoreSamplesPerFrame) {
  const scene::SceneDesc sc = scene::parse_scene(R"(
[clip]
fps = 24
frames = 48
[[bird]]
species = "sparrow"
position = [0, 2, 0]
mode = "level"
)",
                                                 "sparrow.toml");
  const motion::Flight f = motion::plan(sc.birds[0], sc.clip);
  const double hz = sc.birds[0].species.wingbeat_hz;
  const int rule = static_cast<int>(std::ceil(8 * hz / sc.clip.fps));  // 8 keys per beat
  const double one = midway_error_deg(f, sc.clip, 1);
  const double ruled = midway_error_deg(f, sc.clip, rule);
  std::printf("sparrow %.1f Hz at 24 fps, LeftArm1 midway error: N=1 %.2f deg", hz, one);
  for (int n : {2, 4, rule, 8, 16})
    std::printf(", N=%d %.2f deg", n, midway_error_deg(f, sc.clip, n));
  std::printf("\n");
  // One key per frame misses the beat's shape; the docs' rule recovers it.
  EXPECT_GT(one, 20.0);
  EXPECT_LT(ruled, 0.2 * one);
}

}  // namespace

namespace {

// One bird exported in its zero pose (one frame), as a user would hand it in.
std::vector<unsigned char> exported_bird(const std::string& name, const motion::Species& species,
                                         const geometry::BirdModel& model, motion::Flight& flight) {
  scene::SceneDesc sc = scene::parse_scene(R"(
[clip]
frames = 2
[[bird]]
position = [0, 2, 0]
)",
                                           "b.toml");
  sc.birds[0].species = species;
  flight = motion::plan(sc.birds[0], sc.clip);
  gltf::ExportDesc desc;
  desc.clip_name = "b";
  desc.times = {0.0};
  desc.routes = false;
  desc.birds.push_back({name, &flight, &model, species.name});
  return gltf::export_gltf(desc, gltf::Container::Glb);
}

TEST(GltfImport, AnExportReadsBackWithTheSpeciesRigAndMeshes) {
  for (const char* name : {"gull", "sparrow", "buzzard"}) {
    const motion::Species& sp = *motion::find_species(name);
    const geometry::BirdModel model = geometry::build_bird(sp);
    motion::Flight flight;
    const auto bytes = exported_bird(std::string(name) + ".", sp, model, flight);
    const gltf::ImportedBird bird = gltf::import_bird_from_memory(bytes.data(), bytes.size(), "");
    EXPECT_TRUE(bird.warnings.empty()) << name << ": " << bird.warnings.front();
    for (motion::Part part : motion::kParts) {
      const size_t i = static_cast<size_t>(motion::index(part));
      EXPECT_LT(glm::length(bird.rig.pivot[i] - sp.rig.pivot[i]), 1e-6)
          << name << " " << motion::part_name(part);
      EXPECT_EQ(bird.model.parts[i].triangles.size(), model.parts[i].triangles.size());
      double worst = 0;
      for (size_t v = 0; v < model.parts[i].positions.size(); ++v)
        worst = std::max(worst, double(glm::length(bird.model.parts[i].positions[v] -
                                                   model.parts[i].positions[v])));
      EXPECT_LT(worst, 1e-6) << name << " " << motion::part_name(part);
    }
    EXPECT_NEAR(bird.rig.arm1_length, sp.rig.arm1_length, 1e-6) << name;
    // The mesh's tip reaches the rig's arm2 length (the procedural wing ends there).
    EXPECT_NEAR(bird.rig.arm2_length, sp.rig.arm2_length, 0.05 * sp.rig.arm2_length) << name;
    EXPECT_NEAR(bird.span_m, sp.span_m, 0.05 * sp.span_m) << name;
  }
}

TEST(GltfImport, PartNamesMayCarryAPrefixEndingInDotColonOrUnderscore) {
  const motion::Species& sp = *motion::find_species("pigeon");
  const geometry::BirdModel model = geometry::build_bird(sp);
  motion::Flight flight;
  for (const char* prefix : {"a.", "kite:", "Bird_"}) {
    const auto bytes =
        exported_bird(std::string(prefix).substr(0, std::strlen(prefix) - 1), sp, model, flight);
    std::string text(bytes.begin(), bytes.end());
    // The exporter names parts "<bird>.<Part>": swap its '.' for the prefix's separator.
    const char sep = prefix[std::strlen(prefix) - 1];
    for (motion::Part part : motion::kParts) {
      const std::string from = std::string(prefix).substr(0, std::strlen(prefix) - 1) + "." +
                               std::string(motion::part_name(part)) + "\"";
      std::string to = from;
      to[std::strlen(prefix) - 1] = sep;
      for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + 1))
        text.replace(at, from.size(), to);
    }
    const std::vector<unsigned char> renamed(text.begin(), text.end());
    EXPECT_NO_THROW(gltf::import_bird_from_memory(renamed.data(), renamed.size(), "")) << prefix;
  }
  // "MyBody" is not a Body: the prefix must end in a separator.
  auto bytes = exported_bird("a", sp, model, flight);
  std::string text(bytes.begin(), bytes.end());
  text.replace(text.find("\"a.Body\""), 8, "\"aaBody\"");
  const std::vector<unsigned char> renamed(text.begin(), text.end());
  try {
    gltf::import_bird_from_memory(renamed.data(), renamed.size(), "");
    ADD_FAILURE() << "aaBody was taken for Body";
  } catch (const gltf::ImportError& e) {
    EXPECT_NE(std::string(e.what()).find("no node or joint named Body (found: a, aaBody"),
              std::string::npos)
        << e.what();
  }
}

TEST(GltfImport, RescaleScalesMeshesPivotsAndSpanTogether) {
  const motion::Species& sp = *motion::find_species("gull");
  const geometry::BirdModel model = geometry::build_bird(sp);
  motion::Flight flight;
  const auto bytes = exported_bird("g", sp, model, flight);
  gltf::ImportedBird bird = gltf::import_bird_from_memory(bytes.data(), bytes.size(), "");
  const gltf::ImportedBird before = bird;
  gltf::rescale(bird, 2 * before.span_m);
  EXPECT_DOUBLE_EQ(bird.span_m, 2 * before.span_m);
  EXPECT_NEAR(bird.rig.arm1_length, 2 * before.rig.arm1_length, 1e-12);
  const size_t wrist = static_cast<size_t>(motion::index(motion::Part::LeftArm2));
  EXPECT_NEAR(bird.rig.pivot[wrist].x, 2 * before.rig.pivot[wrist].x, 1e-12);
  EXPECT_NEAR(bird.model.parts[wrist].positions[5].z, 2 * before.model.parts[wrist].positions[5].z,
              1e-6);
}

// --- the skinned form ------------------------------------------------------------

// A procedural bird exported --skinned in its zero pose (joints = parts in
// part order, smooth weights at the joints), parsed for editing.
tinygltf::Model smooth_bird(const motion::Species& species, const geometry::BirdModel& model,
                            motion::Flight& flight) {
  scene::SceneDesc sc =
      scene::parse_scene("[clip]\nframes = 2\n[[bird]]\nposition = [0, 2, 0]\n", "b.toml");
  sc.birds[0].species = species;
  flight = motion::plan(sc.birds[0], sc.clip);
  gltf::ExportDesc desc;
  desc.clip_name = "b";
  desc.times = {0.0};
  desc.routes = false;
  desc.skinned = true;
  desc.birds.push_back({"b", &flight, &model, species.name});
  const auto bytes = gltf::export_gltf(desc, gltf::Container::Glb);
  return gltf::parse_model(bytes.data(), bytes.size(), "");
}

gltf::ImportedBird import_model(const tinygltf::Model& m) {
  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  writer.WriteGltfSceneToStream(&m, out, false, true);
  const std::string s = out.str();
  return gltf::import_bird_from_memory(reinterpret_cast<const unsigned char*>(s.data()), s.size(),
                                       "");
}

// The bytes of a primitive's attribute element `i` (tightly packed, as the exporter writes).
template <class T>
T* element(tinygltf::Model& m, int accessor, size_t i) {
  const tinygltf::Accessor& a = m.accessors[static_cast<size_t>(accessor)];
  const tinygltf::BufferView& v = m.bufferViews[static_cast<size_t>(a.bufferView)];
  return reinterpret_cast<T*>(m.buffers[0].data.data() + v.byteOffset + a.byteOffset) + 4 * i;
}

// A new VEC4 accessor of `values` (4 per vertex) at the buffer's end.
int add_vec4(tinygltf::Model& m, const std::vector<float>& values) {
  std::vector<unsigned char>& data = m.buffers[0].data;
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = values.size() * sizeof(float);
  data.resize(data.size() + view.byteLength);
  std::memcpy(data.data() + view.byteOffset, values.data(), view.byteLength);
  m.bufferViews.push_back(view);
  tinygltf::Accessor a;
  a.bufferView = static_cast<int>(m.bufferViews.size() - 1);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = TINYGLTF_TYPE_VEC4;
  a.count = values.size() / 4;
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size() - 1);
}

// The skinned mesh's primitive holding part `part`'s vertices.
tinygltf::Primitive& primitive_of(tinygltf::Model& m, motion::Part part) {
  for (tinygltf::Mesh& mesh : m.meshes)
    for (tinygltf::Primitive& p : mesh.primitives)
      if (m.materials[static_cast<size_t>(p.material)].name.ends_with(
              "." + std::string(motion::part_name(part))))
        return p;
  throw std::runtime_error("no primitive for the part");
}

// The same with every vertex weighted 1.0 to its own part (JOINTS_0's first).
tinygltf::Model skinned_bird(const motion::Species& species, const geometry::BirdModel& model,
                             motion::Flight& flight) {
  tinygltf::Model m = smooth_bird(species, model, flight);
  for (tinygltf::Primitive& p : m.meshes[0].primitives) {
    const int wa = p.attributes["WEIGHTS_0"], ja = p.attributes["JOINTS_0"];
    for (size_t v = 0; v < m.accessors[static_cast<size_t>(wa)].count; ++v) {
      float* w = element<float>(m, wa, v);
      unsigned char* j = element<unsigned char>(m, ja, v);
      w[0] = 1, w[1] = w[2] = w[3] = 0;
      j[1] = j[2] = j[3] = 0;
    }
  }
  return m;
}

// Every LeftArm2 vertex's JOINTS_0 and WEIGHTS_0 set; returns their count.
size_t set_hand_influences(tinygltf::Model& m, const glm::uvec4& joints, const glm::vec4& weights) {
  tinygltf::Primitive& hand = primitive_of(m, motion::Part::LeftArm2);
  const size_t n = m.accessors[static_cast<size_t>(hand.attributes["WEIGHTS_0"])].count;
  for (size_t v = 0; v < n; ++v)
    for (int k = 0; k < 4; ++k) {
      element<unsigned char>(m, hand.attributes["JOINTS_0"], v)[k] =
          static_cast<unsigned char>(joints[k]);
      element<float>(m, hand.attributes["WEIGHTS_0"], v)[k] = weights[k];
    }
  return n;
}

geometry::PartTransforms pose_at(const motion::Flight& f, double t) {
  const motion::Pose p = motion::pose(f, t);
  geometry::PartTransforms out;
  for (int k = 0; k < motion::kPartCount; ++k) out[static_cast<size_t>(k)] = p.part_to_world[k];
  return out;
}

TEST(GltfSkin, ASkinnedExportReadsBackAsASkinThatPosesLikeTheRigidParts) {
  const motion::Species& sp = *motion::find_species("pigeon");
  const geometry::BirdModel model = geometry::build_bird(sp);
  motion::Flight flight;
  const gltf::ImportedBird bird = import_model(skinned_bird(sp, model, flight));
  ASSERT_TRUE(bird.model.skin);
  const geometry::Skin& skin = *bird.model.skin;
  size_t triangles = 0;
  for (motion::Part part : motion::kParts) {
    const size_t i = static_cast<size_t>(motion::index(part));
    triangles += model.parts[i].triangles.size();
    EXPECT_EQ(bird.model.parts[i].triangles.size(), model.parts[i].triangles.size())
        << motion::part_name(part);
    EXPECT_LT(glm::length(bird.rig.pivot[i] - sp.rig.pivot[i]), 1e-6) << motion::part_name(part);
  }
  EXPECT_EQ(skin.mesh.triangles.size(), triangles);
  // Weighted 1.0 each, the skin posed mid-downstroke puts every vertex where
  // its part's rigid transform puts it.
  const geometry::PartTransforms m = pose_at(flight, 0.3);
  std::vector<float> posed(3 * skin.mesh.positions.size());
  std::vector<glm::vec3> normals(skin.mesh.positions.size());
  geometry::pose_skin(skin, m, posed.data(), normals.data());
  double worst = 0;
  for (size_t v = 0; v < skin.mesh.positions.size(); ++v) {
    const size_t k = skin.part[v][0];
    EXPECT_EQ(skin.weight[v][0], 1.0f);
    const glm::dvec3 rigid = m[k].apply(glm::dvec3(skin.mesh.positions[v]) - skin.pivot[k]);
    worst = std::max(
        worst, glm::length(rigid - glm::dvec3(posed[3 * v], posed[3 * v + 1], posed[3 * v + 2])));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(GltfSkin, WristVerticesMoveByABlendOfTheTwoJointsTransforms) {
  const motion::Species& sp = *motion::find_species("pigeon");
  const geometry::BirdModel model = geometry::build_bird(sp);
  motion::Flight flight;
  tinygltf::Model m = skinned_bird(sp, model, flight);
  // Every hand vertex: 0.6 to LeftArm2 (joint 4), 0.4 to LeftArm1 (joint 3).
  const size_t n = set_hand_influences(m, {4, 3, 0, 0}, {0.6f, 0.4f, 0, 0});
  const gltf::ImportedBird bird = import_model(m);
  const geometry::Skin& skin = *bird.model.skin;
  const geometry::PartTransforms pose = pose_at(flight, 0.3);
  std::vector<float> posed(3 * skin.mesh.positions.size());
  std::vector<glm::vec3> normals(skin.mesh.positions.size());
  geometry::pose_skin(skin, pose, posed.data(), normals.data());
  size_t blended = 0;
  double worst = 0, most_bend = 0;
  for (size_t v = 0; v < skin.mesh.positions.size(); ++v) {
    if (skin.weight[v][0] == 1.0f) continue;
    ++blended;
    ASSERT_EQ(skin.part[v][0], 4);
    ASSERT_EQ(skin.part[v][1], 3);
    EXPECT_NEAR(skin.weight[v][0], 0.6f, 1e-6);
    const glm::dvec3 p(skin.mesh.positions[v]);
    const glm::dvec3 by_hand = pose[4].apply(p - skin.pivot[4]);
    const glm::dvec3 by_arm = pose[3].apply(p - skin.pivot[3]);
    const glm::dvec3 got(posed[3 * v], posed[3 * v + 1], posed[3 * v + 2]);
    worst = std::max(worst, glm::length(got - (0.6 * by_hand + 0.4 * by_arm)));
    most_bend = std::max(most_bend, glm::length(by_hand - by_arm));
  }
  EXPECT_EQ(blended, n);
  EXPECT_LT(worst, 1e-5);
  // Mid-downstroke the hand is turned against the arm: away from the wrist
  // the two rigid places of a hand vertex lie centimetres apart, and the
  // blend is neither of them.
  EXPECT_GT(most_bend, 0.01);
}

TEST(GltfSkin, MoreThanFourInfluencesKeepTheHeaviestFourRenormalised) {
  const motion::Species& sp = *motion::find_species("pigeon");
  const geometry::BirdModel model = geometry::build_bird(sp);
  motion::Flight flight;
  tinygltf::Model m = skinned_bird(sp, model, flight);
  const size_t n = set_hand_influences(m, {4, 3, 0, 1}, {0.3f, 0.2f, 0.2f, 0.1f});
  tinygltf::Primitive& hand = primitive_of(m, motion::Part::LeftArm2);
  std::vector<float> weights1(4 * n, 0);
  for (size_t v = 0; v < n; ++v) weights1[4 * v] = 0.2f;  // a fifth, to joint 5 in the second set
  // JOINTS_1 as unsigned bytes: reuse a copy of JOINTS_0's layout.
  tinygltf::Accessor j1 = m.accessors[static_cast<size_t>(hand.attributes["JOINTS_0"])];
  std::vector<unsigned char>& data = m.buffers[0].data;
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = 4 * n;
  for (size_t v = 0; v < n; ++v) data.insert(data.end(), {5, 0, 0, 0});
  m.bufferViews.push_back(view);
  j1.bufferView = static_cast<int>(m.bufferViews.size() - 1);
  j1.byteOffset = 0;
  m.accessors.push_back(j1);
  hand.attributes["JOINTS_1"] = static_cast<int>(m.accessors.size() - 1);
  hand.attributes["WEIGHTS_1"] = add_vec4(m, weights1);
  const gltf::ImportedBird bird = import_model(m);
  const geometry::Skin& skin = *bird.model.skin;
  size_t checked = 0;
  for (size_t v = 0; v < skin.mesh.positions.size(); ++v) {
    if (skin.weight[v][0] == 1.0f) continue;
    ++checked;
    // 0.3 LeftArm2, then 0.2 each of LeftArm1, Body, RightArm1 (ties: the
    // lower part first); Head's 0.1 is dropped, the rest renormalised.
    EXPECT_EQ(skin.part[v][0], 4);
    EXPECT_EQ(skin.part[v][1], 0);
    EXPECT_EQ(skin.part[v][2], 3);
    EXPECT_EQ(skin.part[v][3], 5);
    EXPECT_NEAR(skin.weight[v][0], 0.3 / 0.9, 1e-6);
    EXPECT_NEAR(skin.weight[v][3], 0.2 / 0.9, 1e-6);
  }
  EXPECT_EQ(checked, n);
}

// `export --skinned`: across each joint the wing blends its two parts, ½
// and ½ at the joint and rigid 15 % of the Arm1 length away.
TEST(GltfSkin, TheSkinnedExportBlendsTheWingsAtShoulderAndWrist) {
  const motion::Species& sp = *motion::find_species("gull");
  const geometry::BirdModel model = geometry::build_bird(sp);
  motion::Flight flight;
  const gltf::ImportedBird bird = import_model(smooth_bird(sp, model, flight));
  const geometry::Skin& skin = *bird.model.skin;
  const double reach = 0.15 * sp.rig.arm1_length;
  auto weight_of = [&](size_t v, int part) {
    double w = 0;
    for (int k = 0; k < geometry::kMaxInfluences; ++k)
      if (skin.part[v][static_cast<size_t>(k)] == part) w += skin.weight[v][k];
    return w;
  };
  double body_at_shoulder = 0, arm_at_wrist = 0, far_from_joints = 0;
  size_t blended = 0;
  for (size_t v = 0; v < skin.mesh.positions.size(); ++v) {
    const glm::dvec3 p(skin.mesh.positions[v]);
    float sum = 0;
    int parts = 0;
    for (int k = 0; k < geometry::kMaxInfluences; ++k) {
      sum += skin.weight[v][k];
      parts += skin.weight[v][k] > 0;
    }
    ASSERT_NEAR(sum, 1.0f, 1e-6f);
    // Along the wing (x) from each joint: the blend runs across the span.
    const double shoulder = std::abs(p.x - skin.pivot[3].x),
                 wrist = std::abs(p.x - skin.pivot[4].x);
    if (weight_of(v, 3) > 0 && shoulder < 0.2 * reach)
      body_at_shoulder = std::max(body_at_shoulder, weight_of(v, 0));
    if (weight_of(v, 4) > 0 && wrist < 0.2 * reach)
      arm_at_wrist = std::max(arm_at_wrist, weight_of(v, 3));
    if (parts > 1) ++blended;
    if (parts > 1 && shoulder > 1.01 * reach && wrist > 1.01 * reach &&
        std::abs(p.x - skin.pivot[5].x) > 1.01 * reach &&
        std::abs(p.x - skin.pivot[6].x) > 1.01 * reach)
      far_from_joints = std::max(far_from_joints, double(skin.weight[v][1]));
  }
  EXPECT_GT(blended, 0u);
  EXPECT_GT(body_at_shoulder, 0.4);
  EXPECT_LE(body_at_shoulder, 0.5);
  EXPECT_GT(arm_at_wrist, 0.4);
  EXPECT_LE(arm_at_wrist, 0.5);
  EXPECT_EQ(far_from_joints, 0.0);
}

std::string import_error(const tinygltf::Model& m) {
  try {
    import_model(m);
  } catch (const gltf::ImportError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(GltfSkin, BadSkinsAreOneLineErrors) {
  const motion::Species& sp = *motion::find_species("pigeon");
  const geometry::BirdModel model = geometry::build_bird(sp);
  motion::Flight flight;
  const tinygltf::Model good = skinned_bird(sp, model, flight);
  auto with_weight = [&](float w0, float w1, unsigned char joint) {
    tinygltf::Model m = good;
    tinygltf::Primitive& hand = primitive_of(m, motion::Part::LeftArm2);
    element<float>(m, hand.attributes["WEIGHTS_0"], 2)[0] = w0;
    element<float>(m, hand.attributes["WEIGHTS_0"], 2)[1] = w1;
    element<unsigned char>(m, hand.attributes["JOINTS_0"], 2)[0] = joint;
    return import_error(m);
  };
  EXPECT_NE(with_weight(0.5f, 0, 4).find("vertex 2's weights sum to 0.5, not 1"), std::string::npos)
      << with_weight(0.5f, 0, 4);
  EXPECT_NE(with_weight(1.5f, -0.5f, 4).find("vertex 2 WEIGHTS_0[1] is -0.5; weights must be"),
            std::string::npos)
      << with_weight(1.5f, -0.5f, 4);
  EXPECT_NE(with_weight(1, 0, 9).find("weighs joint 9; the skin has 7 joints"), std::string::npos)
      << with_weight(1, 0, 9);
  tinygltf::Model renamed = good;
  for (tinygltf::Node& node : renamed.nodes)
    if (node.name == "b.LeftArm2") node.name = "LWing";
  EXPECT_NE(import_error(renamed).find("no node or joint named LeftArm2 (found: b, b.Body"),
            std::string::npos)
      << import_error(renamed);
  tinygltf::Model lonely = good;
  primitive_of(lonely, motion::Part::Head).attributes.erase("WEIGHTS_0");
  EXPECT_NE(import_error(lonely).find("JOINTS_0 without WEIGHTS_0"), std::string::npos)
      << import_error(lonely);
}

}  // namespace
