#include "gltf/buffer_builder.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace wingbeat::gltf {

namespace {

int components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 4;
  }
}

}  // namespace

BufferBuilder::BufferBuilder(tinygltf::Model& model) : model_(model) {
  if (model_.buffers.empty()) model_.buffers.emplace_back();
}

int BufferBuilder::add_view(const void* data, std::size_t bytes, int target) {
  std::vector<unsigned char>& buffer = model_.buffers[0].data;
  buffer.resize((buffer.size() + 3) / 4 * 4, 0);  // every view starts 4-byte aligned
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buffer.size();
  view.byteLength = bytes;
  view.target = target;
  buffer.resize(buffer.size() + bytes);
  if (bytes > 0) std::memcpy(buffer.data() + view.byteOffset, data, bytes);
  model_.bufferViews.push_back(std::move(view));
  return static_cast<int>(model_.bufferViews.size() - 1);
}

std::size_t BufferBuilder::add_shared(const void* data, std::size_t bytes) {
  if (shared_view_ < 0) shared_view_ = add_view(nullptr, 0, 0);
  const std::size_t offset = (shared_.size() + 3) / 4 * 4;
  shared_.resize(offset + bytes, 0);
  if (bytes > 0) std::memcpy(shared_.data() + offset, data, bytes);
  return offset;
}

void BufferBuilder::finish() {
  if (shared_view_ < 0) return;
  std::vector<unsigned char>& buffer = model_.buffers[0].data;
  buffer.resize((buffer.size() + 3) / 4 * 4, 0);
  tinygltf::BufferView& view = model_.bufferViews[static_cast<std::size_t>(shared_view_)];
  view.byteOffset = buffer.size();
  view.byteLength = shared_.size();
  buffer.insert(buffer.end(), shared_.begin(), shared_.end());
  // The keys now live in the buffer: a second copy would stay beside it
  // through the serialisation (1.1 GB for the murmuration's whole clip).
  std::vector<unsigned char>().swap(shared_);
  shared_view_ = -1;
}

int BufferBuilder::add_floats(std::span<const float> values, int type, int target,
                              bool with_bounds) {
  const int n = components(type);
  tinygltf::Accessor a;
  if (target == 0) {
    a.byteOffset = add_shared(values.data(), values.size_bytes());
    a.bufferView = shared_view_;
  } else {
    a.bufferView = add_view(values.data(), values.size_bytes(), std::max(target, 0));
  }
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = values.size() / static_cast<std::size_t>(n);
  if (with_bounds) {
    a.minValues.assign(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
    a.maxValues.assign(static_cast<std::size_t>(n), -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::size_t c = i % static_cast<std::size_t>(n);
      a.minValues[c] = std::min(a.minValues[c], double(values[i]));
      a.maxValues[c] = std::max(a.maxValues[c], double(values[i]));
    }
  }
  model_.accessors.push_back(std::move(a));
  return static_cast<int>(model_.accessors.size() - 1);
}

int BufferBuilder::add_vec3(std::span<const glm::vec3> values, int target, bool with_bounds) {
  static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
  return add_floats(std::span(reinterpret_cast<const float*>(values.data()), values.size() * 3),
                    TINYGLTF_TYPE_VEC3, target, with_bounds);
}

int BufferBuilder::add_joints(std::span<const unsigned char> joints) {
  tinygltf::Accessor a;
  a.bufferView = add_view(joints.data(), joints.size(), TINYGLTF_TARGET_ARRAY_BUFFER);
  a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  a.type = TINYGLTF_TYPE_VEC4;
  a.count = joints.size() / 4;
  model_.accessors.push_back(std::move(a));
  return static_cast<int>(model_.accessors.size() - 1);
}

int BufferBuilder::add_zeros_vec3(std::size_t count) {
  tinygltf::Accessor a;
  a.bufferView = -1;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = TINYGLTF_TYPE_VEC3;
  a.count = count;
  a.minValues.assign(3, 0.0);
  a.maxValues.assign(3, 0.0);
  model_.accessors.push_back(std::move(a));
  return static_cast<int>(model_.accessors.size() - 1);
}

int BufferBuilder::add_sparse_floats(std::size_t count, std::span<const unsigned> indices,
                                     std::span<const float> values) {
  tinygltf::Accessor a;
  a.bufferView = -1;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = count;
  a.sparse.isSparse = true;
  a.sparse.count = static_cast<int>(indices.size());
  a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  // (tinygltf 2.7 leaves the offsets uninitialised, always writes them, and
  // holds them as int.)
  const std::size_t at = add_shared(indices.data(), indices.size_bytes());
  const std::size_t values_at = add_shared(values.data(), values.size_bytes());
  if (values_at > std::size_t(std::numeric_limits<int>::max()))
    throw std::length_error("glTF export: over 2 GiB of animation data");
  a.sparse.indices.byteOffset = static_cast<int>(at);
  a.sparse.values.byteOffset = static_cast<int>(values_at);
  a.sparse.indices.bufferView = a.sparse.values.bufferView = shared_view_;
  model_.accessors.push_back(std::move(a));
  return static_cast<int>(model_.accessors.size() - 1);
}

int BufferBuilder::add_bytes(std::span<const unsigned char> bytes) {
  return add_view(bytes.data(), bytes.size(), 0);
}

int BufferBuilder::add_triangles(std::span<const glm::uvec3> triangles) {
  static_assert(sizeof(glm::uvec3) == 3 * sizeof(unsigned));
  tinygltf::Accessor a;
  a.bufferView =
      add_view(triangles.data(), triangles.size_bytes(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = triangles.size() * 3;
  model_.accessors.push_back(std::move(a));
  return static_cast<int>(model_.accessors.size() - 1);
}

}  // namespace wingbeat::gltf
