// Reading a glTF accessor's elements with every index, offset and length
// checked against the buffers first: a hostile file gets an ImportError,
// never a read out of bounds.
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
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

// JOINTS_n: VEC4 UNSIGNED_BYTE or UNSIGNED_SHORT (glTF §3.7.3.3).
std::vector<glm::uvec4> read_joints(const tinygltf::Model& m, int accessor,
                                    const std::string& what);
// WEIGHTS_n: VEC4, FLOAT or normalized UNSIGNED_BYTE/SHORT, as stored (the
// caller checks them).
std::vector<glm::vec4> read_weights(const tinygltf::Model& m, int accessor,
                                    const std::string& what);
// A skin's inverseBindMatrices: MAT4 FLOAT, column-major.
std::vector<glm::dmat4> read_mat4(const tinygltf::Model& m, int accessor, const std::string& what);

}  // namespace wingbeat::gltf
