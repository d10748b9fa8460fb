#include "regress/compare_display.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "frames/frame_pattern.h"
#include "frames/frame_writer.h"
#include "frames/srgb.h"

namespace wingbeat::image {
namespace {

int channel_index(const StoredImage& image, const char* name) {
  const auto it = std::find(image.channels.begin(), image.channels.end(), name);
  return it == image.channels.end() ? -1 : int(it - image.channels.begin());
}

}  // namespace

std::unique_ptr<Canvas> display_canvas(const StoredImage& image) {
  std::array<int, 3> rgb = {channel_index(image, "R"), channel_index(image, "G"),
                            channel_index(image, "B")};
  if (rgb[0] < 0 || rgb[1] < 0 || rgb[2] < 0) {
    const int grey = std::max(channel_index(image, "Y"), 0);
    rgb = {grey, grey, grey};
  }
  auto canvas = std::make_unique<Canvas>(image.width(), image.height(), Rgb{0, 0, 0});
  auto* out = static_cast<float*>(canvas->buffer().localpixels());
  const auto* in = static_cast<const float*>(image.pixels.localpixels());
  const std::size_t nc = image.channels.size();
  const std::size_t n = std::size_t(image.width()) * std::size_t(image.height());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < 3; ++c) {
      const float v = in[i * nc + std::size_t(rgb[c])];
      if (std::isnan(v))
        out[i * 3 + c] = 0.0f;  // the heat map marks it; quantising NaN is undefined
      else
        out[i * 3 + c] = image.linear ? srgb_encode(v) : std::clamp(v, 0.0f, 1.0f);
    }
  return canvas;
}

void write_canvas(const std::string& path, const Canvas& canvas) {
  if (!output_format(path))
    throw WriteError("cannot write " + path +
                     ": unknown image format (use .png, .exr, .tif or .jpg)");
  WriteOptions options;
  options.alpha = false;
  write_frame(path, canvas.to_frame_image(), FrameMetadata{}, options);
}

}  // namespace wingbeat::image
