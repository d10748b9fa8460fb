// A user's bird from glTF, rigid-parts form (docs/gltf.md): nodes named by
// the rig's parts (Body, Head, Tail, LeftArm1, LeftArm2, RightArm1,
// RightArm2, optionally after a prefix ending in '.', ':' or '_'), their rest
// transforms the spec's zero pose; each node's meshes, and those of its
// children that are not parts, move with that part.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "geometry/bird_mesh.h"
#include "gltf/gltf_file.h"
#include "gltf/gltf_mesh.h"
#include "motion/rig.h"

namespace wingbeat::gltf {

// Coordinates beyond this (metres, after the file's own transforms) are
// refused: no bird is that large, and such numbers break the ray tracer.
inline constexpr double kMaxBirdCoordinate = 1000;

struct ImportedBird {
  geometry::BirdModel model;          // each part's mesh in its part's frame
  motion::Rig rig;                    // pivots from the nodes' rest transforms
  double span_m = 0;                  // wingtip to wingtip at rest
  std::vector<std::string> warnings;  // what was read only in part, or ignored
};

// Reads `path` (.glb or .gltf; buffers a .gltf names are read from its folder).
// `decoder` reads baseColorTexture images; without one they are named in a
// warning and left out.
ImportedBird import_bird(const std::string& path, const ImageDecoder& decoder = {});
// The same from bytes in memory; `base_dir` is where a .gltf's external
// buffers are, "" to refuse them (the fuzz target).
ImportedBird import_bird_from_memory(const unsigned char* data, std::size_t size,
                                     const std::string& base_dir, const ImageDecoder& decoder = {});

// The bird scaled about its body origin so its span is `span_m`.
void rescale(ImportedBird& bird, double span_m);

}  // namespace wingbeat::gltf
