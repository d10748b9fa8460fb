// Reading a glTF accessor's elements with every index, offset and length
// checked against the buffers first: a hostile file gets an ImportError,
// never a read out of bounds.
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace wingbeat::gltf {

// FLOAT VEC3 (POSITION, NORMAL).
std::vector<glm::vec3> read_vec3(const tinygltf::Model& m, int accessor, const std::string& what);
// COLOR_0: VEC3 or VEC4 (alpha dropped), FLOAT or normalized UNSIGNED_BYTE/SHORT.
std::vector<glm::vec3> read_color(const tinygltf::Model& m, int accessor, const std::string& what);
// TEXCOORD_0: VEC2, FLOAT or normalized UNSIGNED_BYTE/SHORT (not clamped:
// coordinates outside [0, 1] wrap).
std::vector<glm::vec2> read_uv(const tinygltf::Model& m, int accessor, const std::string& what);
// Indices: SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT.
std::vector<std::uint32_t> read_indices(const tinygltf::Model& m, int accessor,
                                        const std::string& what);

}  // namespace wingbeat::gltf
