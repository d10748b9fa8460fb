#include "frames/frame_reader.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string_view>
#include <vector>

#include "frames/srgb.h"

namespace wingbeat::image {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw ReadError("cannot read " + path + ": " + why);
}

// Asks for alpha as stored: the reader premultiplies after decoding sRGB,
// which OIIO's own association (in encoded values) would get wrong.
std::unique_ptr<OIIO::ImageInput> open_input(const std::string& path,
                                             std::string* error = nullptr) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  // Always taken, so that a failure here cannot leak into a later message.
  if (!in) {
    const std::string message = OIIO::geterror();
    if (error) *error = message;
  }
  return in;
}

int channel(const OIIO::ImageSpec& spec, const char* name) {
  return spec.channelindex(name);
}

bool is_float_format(const OIIO::ImageSpec& spec) {
  return spec.format.basetype == OIIO::TypeDesc::FLOAT ||
         spec.format.basetype == OIIO::TypeDesc::HALF ||
         spec.format.basetype == OIIO::TypeDesc::DOUBLE;
}

}  // namespace

bool frame_is_complete(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec) || std::filesystem::file_size(path, ec) == 0 ||
      ec)
    return false;
  auto in = open_input(path);
  if (!in) return false;
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) return false;
  std::vector<float> pixels(std::size_t(spec.image_pixels()) * std::size_t(spec.nchannels));
  const bool ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data());
  const bool clean = ok && !in->has_error();
  in->geterror();
  return clean;
}

FrameImage read_frame(const std::string& path) {
  std::string error;
  auto in = open_input(path, &error);
  if (!in) {
    std::error_code ec;
    fail(path, std::filesystem::exists(path, ec) ? error : "no such file");
  }
  const OIIO::ImageSpec spec = in->spec();
  const std::size_t nc = std::size_t(spec.nchannels);
  std::vector<float> pixels(std::size_t(spec.image_pixels()) * nc);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()) ||
      in->has_error())
    fail(path, in->geterror());

  FrameImage image;
  image.width = spec.width;
  image.height = spec.height;
  const std::size_t n = image.pixel_count();

  // A grey image's one channel (Y, or unnamed) stands for R, G and B.
  int rgb[3] = {channel(spec, "R"), channel(spec, "G"), channel(spec, "B")};
  if (rgb[0] < 0) {
    const int grey = channel(spec, "Y") >= 0 ? channel(spec, "Y") : spec.nchannels == 1 ? 0 : -1;
    rgb[0] = rgb[1] = rgb[2] = grey;
  }
  for (int c : rgb)
    if (c < 0) fail(path, "it has no R, G and B channels");
  const int a = channel(spec, "A");
  const bool encoded = !is_float_format(spec);

  image.rgba.resize(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = &pixels[i * nc];
    const float alpha = a >= 0 ? p[a] : 1.0f;
    for (int c = 0; c < 3; ++c) {
      const float v = p[rgb[c]];
      image.rgba[4 * i + std::size_t(c)] = encoded ? srgb_decode(v) * alpha : v;
    }
    image.rgba[4 * i + 3] = alpha;
  }

  if (const int z = channel(spec, "Z"); z >= 0) {
    image.depth.resize(n);
    for (std::size_t i = 0; i < n; ++i) image.depth[i] = pixels[i * nc + std::size_t(z)];
  }
  // Normal.X/Y/Z since issue 17; N.x/y/z in frames written before.
  int nx = channel(spec, "Normal.X"), ny = channel(spec, "Normal.Y"),
      nz = channel(spec, "Normal.Z");
  if (nx < 0 || ny < 0 || nz < 0)
    nx = channel(spec, "N.x"), ny = channel(spec, "N.y"), nz = channel(spec, "N.z");
  if (nx >= 0 && ny >= 0 && nz >= 0) {
    image.normal.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const float* p = &pixels[i * nc];
      image.normal[i] = {p[nx], p[ny], p[nz]};
    }
  }
  if (const int id = channel(spec, "id"); id >= 0) {
    image.id.resize(n);
    for (std::size_t i = 0; i < n; ++i) image.id[i] = pixels[i * nc + std::size_t(id)];
  }
  return image;
}

FrameMetadata read_frame_metadata(const std::string& path) {
  std::string error;
  auto in = open_input(path, &error);
  if (!in) fail(path, error);
  const OIIO::ImageSpec& spec = in->spec();
  FrameMetadata m;
  m.software = spec.get_string_attribute("Software");
  bool found = false;
  for (std::string_view name : kMetadataNames) {
    if (const OIIO::ParamValue* p = spec.find_attribute(name)) {
      set_metadata_field(m, name, p->get_string());
      found = true;
    }
  }
  // TIFF and JPEG: the name=value lines write_frame put in the description.
  if (!found) {
    const std::string description = spec.get_string_attribute("ImageDescription");
    std::string_view rest = description;
    while (!rest.empty()) {
      const std::size_t end = std::min(rest.find('\n'), rest.size());
      const std::string_view line = rest.substr(0, end);
      if (const std::size_t eq = line.find('='); eq != std::string_view::npos)
        set_metadata_field(m, line.substr(0, eq), line.substr(eq + 1));
      rest.remove_prefix(std::min(end + 1, rest.size()));
    }
  }
  return m;
}

}  // namespace wingbeat::image
