// A prop from glTF (`[[prop]] mesh = "tower.glb"`, docs/gltf.md): every
// triangle mesh of the file at its nodes' rest transforms, in the file's own
// frame (the scene's position, rotation and scale are the renderer's).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "geometry/prop_model.h"
#include "gltf/gltf_file.h"
#include "gltf/gltf_mesh.h"

namespace wingbeat::gltf {

// Coordinates beyond this (metres, in the file's frame) are refused: larger
// than any scene (the scene file's own limit is 10^6 m).
inline constexpr double kMaxPropCoordinate = 100'000;

struct ImportedProp {
  geometry::PropModel model;
  std::vector<std::string> warnings;  // what was read only in part, or ignored
};

// `decoder` as for import_bird.
ImportedProp import_prop(const std::string& path, const ImageDecoder& decoder = {});
// From bytes in memory; `base_dir` as for import_bird_from_memory.
ImportedProp import_prop_from_memory(const unsigned char* data, std::size_t size,
                                     const std::string& base_dir, const ImageDecoder& decoder = {});

}  // namespace wingbeat::gltf
