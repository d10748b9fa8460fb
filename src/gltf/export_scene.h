// A scene's generated flight as glTF 2.0 (docs/gltf.md): one node per bird,
// the rig under it as `<bird>.<Part>` nodes parented as spec §2, meshes
// shared per species part, one LINEAR animation of every moving node (a
// flock of more than ExportDesc::birds_per_animation birds: one animation per
// that many birds), the camera, the sun (KHR_lights_punctual) and the routes
// (LINE_STRIP).
#pragma once

#include <cstddef>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/bird_mesh.h"
#include "geometry/prop_model.h"
#include "motion/flight.h"
#include "scene/scene_desc.h"

namespace wingbeat::gltf {

// The camera at one sample time, as a glTF camera node: it looks down its
// local −Z with +Y up (glTF §3.10.2).
struct CameraKey {
  glm::dvec3 position{0};
  glm::dquat rotation{1, 0, 0, 0};
};

struct CameraTrack {
  double yfov_rad = 0.7;
  double aspect = 16.0 / 9.0;
  std::vector<CameraKey> keys;  // one per ExportDesc::times
};

struct ExportBird {
  std::string name;
  const motion::Flight* flight = nullptr;
  const geometry::BirdModel* model = nullptr;
  std::string model_key;  // birds with one key share their meshes
};

// Static scenery: one node with the scene's placement, the file's meshes on it.
struct ExportProp {
  std::string name;
  const geometry::PropModel* model = nullptr;
  std::string model_key;  // props with one key share their mesh
  glm::dvec3 translation{0};
  glm::dquat rotation{1, 0, 0, 0};
  glm::dvec3 scale{1};
};

struct ExportDesc {
  std::string clip_name;
  std::vector<ExportBird> birds;
  std::vector<ExportProp> props;
  std::vector<double> times;  // seconds, strictly increasing
  bool routes = true;
  // One skinned mesh per bird (the rig's part nodes its joints, each vertex
  // weighted 1.0 to its part) instead of a mesh on each part node.
  bool skinned = false;
  glm::vec3 route_color{1.0f, 0.35f, 0.1f};
  std::optional<CameraTrack> camera;
  std::optional<scene::SunDesc> sun;
  // Birds whose channels share one animation: the first this many birds
  // (and the camera) in the animation named after the clip, the next in
  // `<clip>.2`, ...; 0 puts every bird in one animation. Why: the Khronos
  // glTF-Validator checks each channel against every later one of its
  // animation (quadratic in its channels), docs/gltf.md.
  static constexpr std::size_t kBirdsPerAnimation = 1000;
  std::size_t birds_per_animation = kBirdsPerAnimation;
};

// The sample times of `frames` (each at (k − 1)/fps) with `samples_per_frame`
// evenly spaced samples in each interval between consecutive listed frames.
std::vector<double> sample_times(const motion::Clip& clip, const std::vector<int>& frames,
                                 int samples_per_frame);

// The rotation that turns glTF's camera frame (looking down −Z, +Y up) into
// a camera looking along `forward` with `up` (both unit, orthogonal).
glm::dquat camera_rotation(const glm::dvec3& forward, const glm::dvec3& up);

enum class Container { Glb, Gltf };

// The file's bytes: binary glTF, or JSON with the buffer as a data URI.
std::vector<unsigned char> export_gltf(const ExportDesc& desc, Container container);

// The same in two steps, so that a caller can free what the model no longer
// needs (the flights, ExportDesc's pointees) before the serialiser builds
// its JSON tree beside the model, and can stream the file instead of holding
// its bytes: the 100 000-bird murmuration's flights are about 1 GB.
class GltfModel {
 public:
  explicit GltfModel(const ExportDesc& desc);
  ~GltfModel();
  GltfModel(const GltfModel&) = delete;
  GltfModel& operator=(const GltfModel&) = delete;
  // Writes the file to `out` (binary glTF, or JSON with its buffer as a
  // data URI); throws std::runtime_error when tinygltf fails.
  void write(Container container, std::ostream& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wingbeat::gltf
