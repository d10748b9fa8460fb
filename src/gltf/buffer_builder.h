// Packs typed arrays into a model's single buffer: one buffer view per
// accessor, every view 4-byte aligned (glTF §3.6.2.4), min/max filled where
// the format requires them (POSITION, animation input).
#pragma once

#include <tiny_gltf.h>

#include <cstddef>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace wingbeat::gltf {

inline constexpr int kOwnView = -1;

class BufferBuilder {
 public:
  explicit BufferBuilder(tinygltf::Model& model);

  // `values` holds count × components floats; `type` is TINYGLTF_TYPE_SCALAR,
  // _VEC3 or _VEC4; `target` 0 (animation data) or TINYGLTF_TARGET_ARRAY_BUFFER.
  // Data without a target (animation keys) all goes into one buffer view, so
  // a flock's channels add accessors, not views; kOwnView
  // (a skin's inverse bind matrices, whose view glTF keeps to that use)
  // gets a view of its own.
  int add_floats(std::span<const float> values, int type, int target, bool with_bounds);
  int add_vec3(std::span<const glm::vec3> values, int target, bool with_bounds);
  // Triangle corners as one UNSIGNED_INT index accessor.
  int add_triangles(std::span<const glm::uvec3> triangles);
  // JOINTS_0: VEC4 of UNSIGNED_BYTE joint indices, 4 per vertex.
  int add_joints(std::span<const unsigned char> joints);
  // `count` VEC3 zeros (min and max 0): an accessor without a buffer view,
  // which glTF reads as all zeros (§3.6.2.3), so it costs no bytes.
  int add_zeros_vec3(std::size_t count);
  // `count` SCALAR floats, all 0 but values[i] at indices[i] (strictly
  // increasing, at least one): a sparse accessor without a buffer view
  // (§3.6.2.3), 8 bytes a non-zero value instead of 4 bytes every value.
  int add_sparse_floats(std::size_t count, std::span<const unsigned> indices,
                        std::span<const float> values);
  // Places the shared view's bytes in the buffer: call once, after the last add.
  void finish();
  // Bytes as they are (an embedded image): a buffer view, no accessor.
  int add_bytes(std::span<const unsigned char> bytes);

 private:
  int add_view(const void* data, std::size_t bytes, int target);
  // Appends to the shared view's bytes; returns their offset in the view.
  std::size_t add_shared(const void* data, std::size_t bytes);
  tinygltf::Model& model_;
  std::vector<unsigned char> shared_;
  int shared_view_ = -1;
};

}  // namespace wingbeat::gltf
