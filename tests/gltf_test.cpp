// The glTF export read back with tinygltf: names and hierarchy of the rig,
// the animation reproducing the motion core's forward kinematics, meshes
// shared in flocks, quaternions in one hemisphere, the route as a line.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstring>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <map>

#include "geometry/bird_mesh.h"
#include "gltf/export_scene.h"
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

std::unique_ptr<Exported> export_scene(int samples_per_frame, gltf::Container container) {
  auto e = std::make_unique<Exported>();
  e->sc = scene::parse_scene(kScene, "test.toml");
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
      const float* v = floats(m, a.samplers[static_cast<size_t>(c.sampler)].output);
      if (c.target_path == "translation")
        t.translation = {v[3 * k], v[3 * k + 1], v[3 * k + 2]};
      else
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

}  // namespace
