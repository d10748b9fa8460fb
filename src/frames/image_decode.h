// An image file's bytes in memory (a glTF's embedded PNG or JPEG) decoded by
// OpenImageIO into RGB values as stored (0..1, not linearised).
#pragma once

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace wingbeat::image {

// Images with more pixels are refused before decoding: 4096 × 4096 is past
// any texture a bird or prop needs, and bounds the memory a file can ask for.
inline constexpr std::size_t kMaxDecodedPixels = std::size_t{4096} * 4096;

struct DecodedImage {
  int width = 0, height = 0;
  std::vector<float> rgb;  // row-major from the top row, 3 values a pixel
};

struct DecodeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// PNG or JPEG, told apart by their signatures; grey becomes RGB, alpha is dropped.
DecodedImage decode_image(std::span<const unsigned char> bytes);

}  // namespace wingbeat::image
