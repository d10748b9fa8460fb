// Pictures of compared images for people: the report's reference and result
// thumbnails and the base of the heat map.
#pragma once

#include <memory>
#include <string>

#include "figure/canvas.h"
#include "regress/compare_image.h"

namespace wingbeat::image {

// The image's colour as a viewer shows it: R G B by name (or a grey Y, or
// the first channel), linear float data sRGB-encoded, 8- and 16-bit values as
// stored; clamped to [0, 1]. Alpha was associated on reading, so transparent
// parts show over black.
std::unique_ptr<Canvas> display_canvas(const StoredImage& image);

// Writes `canvas` as an opaque RGB image in the format the extension names
// (.png, .exr, .tif, .jpg), atomically, through write_frame; WriteError.
void write_canvas(const std::string& path, const Canvas& canvas);

}  // namespace wingbeat::image
