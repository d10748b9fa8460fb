#include "frames/srgb.h"

#include <algorithm>
#include <cmath>

namespace wingbeat::image {

// A NaN from the film must not reach a file as an arbitrary byte: it becomes 0.
static float clamp01(float v) {
  return v > 0.0f ? std::min(v, 1.0f) : 0.0f;
}

float srgb_encode(float linear) {
  const float v = clamp01(linear);
  if (v <= 0.0031308f) return 12.92f * v;
  return 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

float srgb_decode(float encoded) {
  const float v = clamp01(encoded);
  if (v <= 0.04045f) return v / 12.92f;
  return std::pow((v + 0.055f) / 1.055f, 2.4f);
}

std::uint8_t quantize8(float encoded) {
  return static_cast<std::uint8_t>(std::lround(clamp01(encoded) * 255.0f));
}

std::uint16_t quantize16(float encoded) {
  return static_cast<std::uint16_t>(std::lround(clamp01(encoded) * 65535.0f));
}

}  // namespace wingbeat::image
