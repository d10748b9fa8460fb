#include "regress/compare_image.h"

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <memory>

#include "frames/frame_reader.h"

namespace wingbeat::image {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw ReadError("cannot read " + path + ": " + why);
}

bool is_float(const OIIO::TypeDesc& t) {
  return t.basetype == OIIO::TypeDesc::FLOAT || t.basetype == OIIO::TypeDesc::HALF ||
         t.basetype == OIIO::TypeDesc::DOUBLE;
}

}  // namespace

StoredImage read_stored_image(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) fail(path, "it is a folder");
  // ImageInput rather than ImageBuf(path): ImageBuf reads through OIIO's
  // shared cache, which may hand back an older copy of a file rewritten since.
  auto in = OIIO::ImageInput::open(path);
  if (!in) fail(path, OIIO::geterror());
  const OIIO::ImageSpec spec = in->spec();
  if (spec.deep) fail(path, "deep images are not supported");
  if (spec.depth > 1) fail(path, "volume images are not supported");
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) fail(path, "it holds no pixels");

  OIIO::ImageSpec float_spec(spec.width, spec.height, spec.nchannels, OIIO::TypeDesc::FLOAT);
  float_spec.channelnames = spec.channelnames;
  StoredImage image;
  image.path = path;
  image.pixels.reset(float_spec);
  // ImageBuf owns the pixels; read straight into them.
  auto* data = static_cast<float*>(image.pixels.localpixels());
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, data) || in->has_error())
    fail(path, in->geterror());
  image.channels = spec.channelnames;
  image.x = spec.x;
  image.y = spec.y;
  image.linear = is_float(spec.format);
  return image;
}

}  // namespace wingbeat::image
