// What a frame file records about how it was made, so a frame found on disk
// can be traced back to its scene, sample count, seed and Embree build.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace wingbeat::image {

// The camera a frame was seen through, for the EXR header (OpenEXR's
// standard worldToCamera and worldToNDC attributes; matrices row-major for
// row vectors, p' = p · M, as Imath's M44f).
struct CameraHeader {
  std::array<float, 16> world_to_camera{};
  std::array<float, 16> world_to_ndc{};
  float focal_mm = 0;
  float aperture_mm[2] = {0, 0};  // film back, horizontal and vertical
  float clip[2] = {0, 0};         // near and far, metres
};

// Empty or unset fields are not written. `Software` ("wingbeat <version>") is
// always written.
struct FrameMetadata {
  std::string scene;                  // wingbeat:scene
  std::optional<int> frame;           // wingbeat:frame
  std::optional<int> spp;             // wingbeat:spp, samples per pixel
  std::optional<std::uint64_t> seed;  // wingbeat:seed
  std::string embree_version;         // wingbeat:embree_version
  std::string embree_isa;             // wingbeat:embree_isa
  // The scene and every flag that changes a pixel, hashed (app/frame_check.h).
  std::string scene_hash;  // wingbeat:scene_hash
  // The display / view (+ look) the pixels went through; not in an EXR,
  // which stays scene-linear (frames/display_transform.h).
  std::string view;                    // wingbeat:view
  std::optional<CameraHeader> camera;  // EXR only
  // Read back only: the `Software` attribute every frame gets.
  std::string software;
};

// Every attribute name a FrameMetadata field is written under.
inline constexpr std::string_view kMetadataNames[] = {
    "wingbeat:scene",          "wingbeat:frame",      "wingbeat:spp",        "wingbeat:seed",
    "wingbeat:embree_version", "wingbeat:embree_isa", "wingbeat:scene_hash", "wingbeat:view"};

// The set fields as (attribute name, text) pairs, in the order above. The seed
// is text in every format: none has a 64-bit integer attribute, and a seed cut
// to 32 bits would not reproduce the frame.
std::vector<std::pair<std::string, std::string>> metadata_fields(const FrameMetadata& metadata);

// Sets the field an attribute name stands for from its text; other names,
// and numbers that do not parse, are ignored.
void set_metadata_field(FrameMetadata& metadata, std::string_view name, std::string_view text);

}  // namespace wingbeat::image
