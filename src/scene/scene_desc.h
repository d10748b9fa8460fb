// A scene file after parsing: plain data, every value validated and every
// default filled in, angles in radians. docs/scene-format.md is its reference.
#pragma once

#include <cmath>
#include <cstdint>
#include <glm/vec3.hpp>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "motion/flight.h"
#include "util/angles.h"

namespace wingbeat::scene {

inline constexpr double kRadiansPerDegree = util::kRadPerDeg;

// Where a value came from in the scene file, for messages that are raised
// after loading (e.g. a --frames range outside the clip). line 0 = not from
// the file (a default).
struct SourcePos {
  std::uint32_t line = 0;
  std::uint32_t column = 0;
  bool known() const { return line != 0; }
};

struct CameraDesc {
  enum class Mode { Fixed, Follow, Orbit };
  Mode mode = Mode::Fixed;
  double fov_rad = 40.0 * kRadiansPerDegree;  // vertical field of view
  glm::dvec3 up{0, 1, 0};                     // unit length

  // fixed
  glm::dvec3 position{0, 0, 0};
  glm::dvec3 look_at{0, 0, 1};
  bool auto_frame = false;  // fixed without position/look_at: the renderer frames the routes

  // follow: the camera rides with a bird, `follow_offset` in the bird's heading
  // frame (+Z forward, +Y up, +X the bird's left), smoothed over
  // `follow_smoothing_s` so wing beats and bank do not shake it. Without an
  // offset the renderer scales one to the bird's span
  // (render::default_follow_offset), so every species fills the frame alike.
  // A scene without a [camera] table follows bird 0 so.
  int follow_bird = 0;  // index into SceneDesc::birds, checked to exist
  std::optional<glm::dvec3> follow_offset;
  double follow_smoothing_s = 0.5;

  // orbit: circles `orbit_center` at `orbit_radius`, `orbit_height` above it,
  // `orbit_turns` times over the clip, starting at `orbit_start_rad` (measured
  // from +Z towards +X, as the sun's azimuth). The centre defaults to the middle
  // of what the birds occupy: their routes' control points and the positions
  // of birds flapping in place.
  glm::dvec3 orbit_center{0, 0, 0};
  double orbit_radius = 10;
  double orbit_height = 0;
  double orbit_turns = 1;
  double orbit_start_rad = 0;

  SourcePos pos;  // the [camera] table (or its mode key)
};

struct SunDesc {
  double elevation_rad = 45.0 * kRadiansPerDegree;
  double azimuth_rad = 135.0 * kRadiansPerDegree;  // from +Z towards +X, in [0, 2π)
  double angular_diameter_rad = 2.0 * kRadiansPerDegree;
  double intensity = 3.0;
  glm::dvec3 color{1.0, 0.95, 0.9};  // linear RGB

  // Unit vector from the scene towards the sun.
  glm::dvec3 direction() const {
    const double c = std::cos(elevation_rad);
    return {c * std::sin(azimuth_rad), std::sin(elevation_rad), c * std::cos(azimuth_rad)};
  }
};

struct SkyDesc {
  enum class Kind { Gradient, None };
  Kind kind = Kind::Gradient;
  glm::dvec3 zenith{0.25, 0.45, 0.85};
  glm::dvec3 horizon{0.8, 0.85, 0.9};
  double intensity = 1.0;
};

struct GroundDesc {
  enum class Kind { Plain, Checker, None };
  Kind kind = Kind::Checker;
  double height = 0;  // world y of the ground plane
  glm::dvec3 color{0.5, 0.5, 0.5};
  glm::dvec3 color2{0.35, 0.35, 0.35};  // the checker's second colour
  double checker_size = 1.0;            // metres per square
};

// What an EXR frame holds ([render] passes, docs/compositing.md). Other
// formats hold the beauty only.
struct PassSet {
  bool beauty = true;        // R G B A, premultiplied
  bool depth = true;         // Z
  bool normal = true;        // Normal.X/Y/Z
  bool id = true;            // id: render::frame_id(bird, part)
  bool cryptomatte = false;  // CryptoObject00.., CryptoMaterial00..
  bool vector = false;       // forward.u/v, backward.u/v
};

struct RenderDesc {
  // The pixel filter (render/pixel_filter.h), each of radius 1.5 px but the box.
  enum class Filter { Box, Gaussian, BlackmanHarris };
  int width = 960;
  int height = 540;
  int spp = 16;
  double shutter = 0.5;  // fraction of a frame interval the shutter is open
  std::uint32_t seed = 0;
  int time_steps = 5;  // motion-blur time steps per instance (Embree allows up to 129)
  bool draw_route = false;
  bool draw_control_points = false;
  double route_radius = 0.03;              // metres
  glm::dvec3 route_color{1.0, 0.35, 0.1};  // linear RGB of the drawn route
  std::string isa;                         // Embree ISA pin ("" = Embree's choice)
  int threads = 0;                         // 0 = all cores
  PassSet passes;
  int cryptomatte_levels = 6;  // ranks per Cryptomatte layer (two per EXR layer)
  Filter filter = Filter::BlackmanHarris;
  // The display view of PNG/JPEG/GIF in the project's OCIO config: "filmic"
  // (a soft shoulder over the sRGB curve) or "standard" (the sRGB curve,
  // clipping above 1); docs/colour.md says why filmic. EXR stays scene-linear.
  std::string view = "filmic";
  double noise_threshold = 0;  // adaptive sampling (render/adaptive.h); 0 = off
  int min_spp = 0;             // 0 = 16

  SourcePos resolution_pos;
};

struct OutputDesc {
  enum class Format { Exr, Png, Tiff, Jpeg };
  // A path with one run of '#' that the frame number fills, zero-padded.
  std::string pattern;  // default "out/<clip name>/frame.####.png"
  Format format = Format::Png;
  bool alpha = true;  // false for jpeg, which has no alpha channel

  SourcePos pattern_pos;
};

// A user's bird (`mesh = "my_bird.glb"` on [[bird]] or [flock], docs/gltf.md):
// loaded after the scene, by the glTF module, so messages point back here.
struct UserMesh {
  std::string path;        // resolved against the scene file's folder
  std::string as_written;  // for messages
  std::string key;         // "bird[0].mesh", "flock.mesh"
  SourcePos pos;
  bool span_given = false;  // `span = ...` rescales the file's own size
};

// Static scenery from glTF (`[[prop]]`, docs/gltf.md): a tower to circle, a
// post to land on; loaded after the scene, like a user's bird.
struct PropDesc {
  std::string name;            // "prop0" unless given; unique among props
  UserMesh mesh;               // key "prop[0].mesh"
  glm::dvec3 position{0};      // metres
  glm::dvec3 rotation_rad{0};  // Euler angles about x, y, z, x turned first (Blender's XYZ)
  glm::dvec3 scale{1};         // per axis, > 0
  SourcePos pos;               // the [[prop]] table
};

struct SceneDesc {
  std::string path;  // the scene file, as given
  // scene::content_hash of the parsed file (0 for a scene built in code).
  std::uint64_t content_hash = 0;
  std::string name;  // the clip's name; defaults to the file's stem

  // frame_count = max(2, lround(duration · fps)) when a duration is given or
  // derived: the clip then plays for `duration` seconds, its last frame
  // showing time duration − 1/fps (motion::Clip numbers frames from 1).
  motion::Clip clip;
  bool duration_derived = false;  // neither clip.duration nor clip.frames was given
  SourcePos clip_pos;             // clip.frames / clip.duration, else [clip], else 1:1

  std::vector<motion::FlightDesc> birds;  // [[bird]] tables first, then the flock
  std::vector<std::string> bird_names;    // parallel to birds, unique
  std::vector<SourcePos> bird_pos;        // parallel to birds: the [[bird]] or [flock] table
  // Parallel to birds where given; a bird past its end, or with an empty
  // path, is the species' procedural model.
  std::vector<UserMesh> bird_meshes;
  std::vector<PropDesc> props;  // [[prop]] tables, in file order

  CameraDesc camera;
  SunDesc sun;
  SkyDesc sky;
  GroundDesc ground;
  RenderDesc render;
  OutputDesc output;
};

}  // namespace wingbeat::scene
