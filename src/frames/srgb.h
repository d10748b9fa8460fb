// The sRGB transfer curve (IEC 61966-2-1), used wherever linear film values
// become 8- or 16-bit file values and back. Not gamma 2.2: the two differ most
// in the shadows, where 2.2 crushes dark feathers.
#pragma once

#include <cstdint>

namespace wingbeat::image {

float srgb_encode(float linear);   // linear [0, 1] -> encoded [0, 1], clamped
float srgb_decode(float encoded);  // encoded [0, 1] -> linear [0, 1], clamped

// Round to nearest, never dithered: the same film gives the same file bytes.
std::uint8_t quantize8(float encoded);
std::uint16_t quantize16(float encoded);

}  // namespace wingbeat::image
