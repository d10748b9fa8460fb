#include "frames/image_decode.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cstring>

namespace wingbeat::image {

namespace {

// OpenImageIO picks its reader by the name's extension.
const char* name_for(std::span<const unsigned char> b) {
  if (b.size() >= 8 && std::memcmp(b.data(), "\x89PNG\r\n\x1a\n", 8) == 0) return "texture.png";
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return "texture.jpg";
  throw DecodeError("neither PNG nor JPEG");
}

}  // namespace

DecodedImage decode_image(std::span<const unsigned char> bytes) {
  const char* name = name_for(bytes);
  OIIO::Filesystem::IOMemReader memory(bytes.data(), bytes.size());
  auto in = OIIO::ImageInput::open(name, nullptr, &memory);
  if (!in) throw DecodeError("cannot decode: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw DecodeError("an image of no pixels");
  const std::size_t pixels = std::size_t(spec.width) * std::size_t(spec.height);
  if (pixels > kMaxDecodedPixels)
    throw DecodeError(std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                      " pixels, over the limit of " + std::to_string(kMaxDecodedPixels));
  const int channels = spec.nchannels;
  std::vector<float> all(pixels * std::size_t(channels));
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, all.data()))
    throw DecodeError("cannot decode: " + in->geterror());
  DecodedImage out{spec.width, spec.height, std::vector<float>(pixels * 3)};
  for (std::size_t p = 0; p < pixels; ++p)
    for (int c = 0; c < 3; ++c)
      out.rgb[p * 3 + std::size_t(c)] =
          all[p * std::size_t(channels) + std::size_t(channels >= 3 ? c : 0)];
  return out;
}

}  // namespace wingbeat::image
