// A base-colour texture (glTF baseColorTexture) in linear RGB, sampled
// bilinearly at a texture coordinate with glTF's wrap modes (§3.8.4).
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace wingbeat::geometry {

enum class Wrap { Repeat, ClampToEdge, MirroredRepeat };

struct Texture {
  int width = 0, height = 0;
  std::vector<glm::vec3> texels;  // row-major, row 0 at v = 0 (glTF: the image's top)
  Wrap wrap_s = Wrap::Repeat, wrap_t = Wrap::Repeat;
  // The file's own bytes and MIME type, so an export can embed the image as it was.
  std::vector<unsigned char> encoded;
  std::string mime_type;

  // Bilinear between the four nearest texel centres.
  glm::vec3 sample(glm::vec2 uv) const;
};

}  // namespace wingbeat::geometry
