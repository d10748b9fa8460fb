#include "frames/frame_probe.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <vector>

namespace wingbeat::image {

FrameProbe probe_frame(const std::string& path) {
  FrameProbe probe;
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    probe.error = OIIO::geterror();
    return probe;
  }
  probe.opened = true;
  const OIIO::ImageSpec& spec = in->spec();
  probe.width = spec.width;
  probe.height = spec.height;
  // Bands of 64 scanlines in the native format: no conversion, bounded memory.
  const int band = 64;
  std::vector<unsigned char> buffer(std::size_t(spec.scanline_bytes(true)) * band);
  bool ok = spec.width > 0 && spec.height > 0;
  for (int y = spec.y; ok && y < spec.y + spec.height; y += band) {
    const int end = std::min(y + band, spec.y + spec.height);
    ok = in->read_scanlines(0, 0, y, end, 0, 0, spec.nchannels, OIIO::TypeUnknown, buffer.data());
  }
  probe.complete = ok && !in->has_error();
  probe.error = in->geterror();
  if (!probe.complete && probe.error.empty()) probe.error = "it has no pixels";
  return probe;
}

}  // namespace wingbeat::image
