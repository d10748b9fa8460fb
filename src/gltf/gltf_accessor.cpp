#include "gltf/gltf_accessor.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "gltf/import_bird.h"

namespace wingbeat::gltf {

namespace {

// Where element i's first component starts, after checking that all `count`
// elements of `element_bytes` lie inside the view and the view in its buffer.
struct Layout {
  const unsigned char* base = nullptr;
  std::size_t stride = 0, count = 0;
};

Layout layout(const tinygltf::Model& m, int index, const std::string& what, int want_type,
              std::size_t component_bytes, int components) {
  if (index < 0 || static_cast<std::size_t>(index) >= m.accessors.size())
    throw ImportError(what + ": accessor " + std::to_string(index) + " does not exist");
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
  if (a.sparse.isSparse) throw ImportError(what + ": sparse accessors are not read");
  if (want_type >= 0 && a.type != want_type)
    throw ImportError(what + ": accessor type " + std::to_string(a.type) + ", expected " +
                      std::to_string(want_type));
  Layout l;
  l.count = a.count;
  if (a.count == 0) return l;
  if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= m.bufferViews.size())
    throw ImportError(what + ": no buffer view holds its data");
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= m.buffers.size())
    throw ImportError(what + ": its buffer does not exist");
  const std::vector<unsigned char>& data = m.buffers[static_cast<std::size_t>(v.buffer)].data;
  const std::size_t element = component_bytes * static_cast<std::size_t>(components);
  l.stride = v.byteStride ? v.byteStride : element;
  if (l.stride < element) throw ImportError(what + ": byteStride smaller than an element");
  // Overflow-safe: each term is checked against what it must fit in.
  if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset)
    throw ImportError(what +
                      ": buffer view past the end of its buffer (missing or truncated buffer?)");
  if (a.byteOffset > v.byteLength || (a.count - 1) > (v.byteLength - a.byteOffset) / l.stride ||
      (a.count - 1) * l.stride + element > v.byteLength - a.byteOffset)
    throw ImportError(what + ": " + std::to_string(a.count) +
                      " elements do not fit in their buffer view");
  l.base = data.data() + v.byteOffset + a.byteOffset;
  return l;
}

float load_float(const unsigned char* p) {
  float f;
  std::memcpy(&f, p, sizeof f);
  return f;
}

}  // namespace

std::vector<glm::vec3> read_vec3(const tinygltf::Model& m, int accessor, const std::string& what) {
  if (accessor >= 0 && static_cast<std::size_t>(accessor) < m.accessors.size() &&
      m.accessors[static_cast<std::size_t>(accessor)].componentType !=
          TINYGLTF_COMPONENT_TYPE_FLOAT)
    throw ImportError(what + ": expected FLOAT components");
  const Layout l = layout(m, accessor, what, TINYGLTF_TYPE_VEC3, 4, 3);
  std::vector<glm::vec3> out(l.count);
  for (std::size_t i = 0; i < l.count; ++i) {
    const unsigned char* p = l.base + i * l.stride;
    out[i] = {load_float(p), load_float(p + 4), load_float(p + 8)};
  }
  return out;
}

namespace {

// Component size and the scale that normalises it: FLOAT, or normalised
// UNSIGNED_BYTE / UNSIGNED_SHORT (glTF §3.7.2.1, COLOR_0 and TEXCOORD_n).
std::size_t normalized_bytes(const tinygltf::Accessor& a, const std::string& what, double& scale) {
  switch (a.componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      scale = 1;
      return 4;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      scale = 1.0 / 255;
      return 1;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      scale = 1.0 / 65535;
      return 2;
    default:
      throw ImportError(what + ": expected FLOAT, UNSIGNED_BYTE or UNSIGNED_SHORT");
  }
}

double load_normalized(const unsigned char* p, std::size_t bytes, double scale) {
  if (bytes == 4) return load_float(p);
  if (bytes == 1) return p[0] * scale;
  return (p[0] | p[1] << 8) * scale;
}

const tinygltf::Accessor& accessor_at(const tinygltf::Model& m, int accessor,
                                      const std::string& what) {
  if (accessor < 0 || static_cast<std::size_t>(accessor) >= m.accessors.size())
    throw ImportError(what + ": accessor " + std::to_string(accessor) + " does not exist");
  return m.accessors[static_cast<std::size_t>(accessor)];
}

}  // namespace

std::vector<glm::vec3> read_color(const tinygltf::Model& m, int accessor, const std::string& what) {
  const tinygltf::Accessor& a = accessor_at(m, accessor, what);
  const int components = a.type == TINYGLTF_TYPE_VEC4 ? 4 : 3;
  if (a.type != TINYGLTF_TYPE_VEC3 && a.type != TINYGLTF_TYPE_VEC4)
    throw ImportError(what + ": expected VEC3 or VEC4");
  double scale = 1;
  const std::size_t bytes = normalized_bytes(a, what, scale);
  const Layout l = layout(m, accessor, what, -1, bytes, components);
  std::vector<glm::vec3> out(l.count);
  for (std::size_t i = 0; i < l.count; ++i)
    for (int c = 0; c < 3; ++c) {
      const double v = load_normalized(l.base + i * l.stride + static_cast<std::size_t>(c) * bytes,
                                       bytes, scale);
      out[i][c] = static_cast<float>(std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0);
    }
  return out;
}

std::vector<glm::vec2> read_uv(const tinygltf::Model& m, int accessor, const std::string& what) {
  const tinygltf::Accessor& a = accessor_at(m, accessor, what);
  double scale = 1;
  const std::size_t bytes = normalized_bytes(a, what, scale);
  const Layout l = layout(m, accessor, what, TINYGLTF_TYPE_VEC2, bytes, 2);
  std::vector<glm::vec2> out(l.count);
  for (std::size_t i = 0; i < l.count; ++i)
    for (int c = 0; c < 2; ++c) {
      const double v = load_normalized(l.base + i * l.stride + static_cast<std::size_t>(c) * bytes,
                                       bytes, scale);
      out[i][c] = static_cast<float>(std::isfinite(v) ? v : 0.0);
    }
  return out;
}

std::vector<std::uint32_t> read_indices(const tinygltf::Model& m, int accessor,
                                        const std::string& what) {
  if (accessor < 0 || static_cast<std::size_t>(accessor) >= m.accessors.size())
    throw ImportError(what + ": accessor " + std::to_string(accessor) + " does not exist");
  std::size_t bytes = 0;
  switch (m.accessors[static_cast<std::size_t>(accessor)].componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      bytes = 1;
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      bytes = 2;
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      bytes = 4;
      break;
    default:
      throw ImportError(what + ": expected unsigned byte, short or int indices");
  }
  const Layout l = layout(m, accessor, what, TINYGLTF_TYPE_SCALAR, bytes, 1);
  std::vector<std::uint32_t> out(l.count);
  for (std::size_t i = 0; i < l.count; ++i) {
    const unsigned char* p = l.base + i * l.stride;
    std::uint32_t v = 0;
    std::memcpy(&v, p, bytes);  // little-endian, as glTF stores it
    out[i] = v;
  }
  return out;
}

std::vector<glm::uvec4> read_joints(const tinygltf::Model& m, int accessor,
                                    const std::string& what) {
  const tinygltf::Accessor& a = accessor_at(m, accessor, what);
  std::size_t bytes = 0;
  if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) bytes = 1;
  if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) bytes = 2;
  if (bytes == 0) throw ImportError(what + ": expected UNSIGNED_BYTE or UNSIGNED_SHORT joints");
  const Layout l = layout(m, accessor, what, TINYGLTF_TYPE_VEC4, bytes, 4);
  std::vector<glm::uvec4> out(l.count);
  for (std::size_t i = 0; i < l.count; ++i)
    for (int c = 0; c < 4; ++c) {
      const unsigned char* p = l.base + i * l.stride + static_cast<std::size_t>(c) * bytes;
      out[i][c] = bytes == 1 ? p[0] : static_cast<unsigned>(p[0] | p[1] << 8);
    }
  return out;
}

std::vector<glm::vec4> read_weights(const tinygltf::Model& m, int accessor,
                                    const std::string& what) {
  const tinygltf::Accessor& a = accessor_at(m, accessor, what);
  double scale = 1;
  const std::size_t bytes = normalized_bytes(a, what, scale);
  const Layout l = layout(m, accessor, what, TINYGLTF_TYPE_VEC4, bytes, 4);
  std::vector<glm::vec4> out(l.count);
  for (std::size_t i = 0; i < l.count; ++i)
    for (int c = 0; c < 4; ++c)
      out[i][c] = static_cast<float>(load_normalized(
          l.base + i * l.stride + static_cast<std::size_t>(c) * bytes, bytes, scale));
  return out;
}

std::vector<glm::dmat4> read_mat4(const tinygltf::Model& m, int accessor, const std::string& what) {
  if (accessor_at(m, accessor, what).componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
    throw ImportError(what + ": expected FLOAT components");
  const Layout l = layout(m, accessor, what, TINYGLTF_TYPE_MAT4, 4, 16);
  std::vector<glm::dmat4> out(l.count);
  for (std::size_t i = 0; i < l.count; ++i)
    for (int c = 0; c < 16; ++c)
      out[i][c / 4][c % 4] = load_float(l.base + i * l.stride + static_cast<std::size_t>(c) * 4);
  return out;
}

}  // namespace wingbeat::gltf
