#include "frames/frame_writer.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include "frames/atomic_file.h"
#include "frames/frame_pattern.h"
#include "frames/frame_reader.h"
#include "frames/srgb.h"

#ifndef WINGBEAT_VERSION
#error "WINGBEAT_VERSION must be defined by the build (CMake sets it from the project version)"
#endif

namespace wingbeat::image {
namespace {

constexpr int kPngCompressionLevel = 1;  // zlib: 0 stores, 9 is smallest
constexpr int kPngFilterNone = 0x08;     // libpng's PNG_FILTER_NONE

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw WriteError("cannot write " + path + ": " + why);
}

// OIIO's plugin names for our output formats.
std::string plugin_for(const std::string& format) {
  if (format == "exr") return "openexr";
  if (format == "tif") return "tiff";
  if (format == "jpg") return "jpeg";
  return format;
}

void check_sizes(const std::string& path, const FrameImage& image) {
  auto bad = [&](const std::string& what) { fail(path, what); };
  if (image.width <= 0 || image.height <= 0)
    bad("image is " + std::to_string(image.width) + "x" + std::to_string(image.height));
  const std::size_t n = image.pixel_count();
  if (image.rgba.size() != 4 * n)
    bad("rgba holds " + std::to_string(image.rgba.size()) + " values, expected " +
        std::to_string(4 * n));
  auto check_aov = [&](const char* name, std::size_t size) {
    if (size != 0 && size != n)
      bad(std::string(name) + " holds " + std::to_string(size) + " values, expected " +
          std::to_string(n));
  };
  check_aov("depth", image.depth.size());
  check_aov("normal", image.normal.size());
  check_aov("id", image.id.size());
  if (!image.motion.empty() && image.motion.size() != 4 * n)
    bad("motion holds " + std::to_string(image.motion.size()) + " values, expected " +
        std::to_string(4 * n));
  for (const CryptomatteLayer& c : image.cryptomatte)
    if (c.ranks < 1 || c.values.size() != 2 * std::size_t(c.ranks) * n)
      bad(c.name + " holds " + std::to_string(c.values.size()) + " values for " +
          std::to_string(c.ranks) + " ranks");
}

// The camera as OpenEXR's standard attributes (StandardAttributes: "Position
// and Orientation", "Lens State", "Camera Geometry"); the clip range has none.
void add_camera(OIIO::ImageSpec& spec, const CameraHeader& c) {
  spec.attribute("worldToCamera", OIIO::TypeMatrix44, c.world_to_camera.data());
  spec.attribute("worldToNDC", OIIO::TypeMatrix44, c.world_to_ndc.data());
  spec.attribute("pinholeFocalLength", c.focal_mm);
  spec.attribute("sensorOverallDimensions", OIIO::TypeFloat2, c.aperture_mm);
  spec.attribute("wingbeat:clip", OIIO::TypeFloat2, c.clip);
}

// The metadata every Cryptomatte type needs (spec 1.2.0, "Metadata").
void add_cryptomatte(OIIO::ImageSpec& spec, const std::vector<CryptomatteLayer>& layers) {
  for (const CryptomatteLayer& c : layers) {
    const std::string prefix = "cryptomatte/" + c.key + "/";
    spec.attribute(prefix + "name", c.name);
    spec.attribute(prefix + "hash", "MurmurHash3_32");
    spec.attribute(prefix + "conversion", "uint32_to_float32");
    spec.attribute(prefix + "manifest", c.manifest);
  }
}

void add_metadata(OIIO::ImageSpec& spec, const std::string& format, const FrameMetadata& m) {
  spec.attribute("Software", "wingbeat " WINGBEAT_VERSION);
  if (format == "exr" && m.camera) add_camera(spec, *m.camera);
  const auto fields = metadata_fields(m);
  for (const auto& [name, text] : fields) {
    // EXR keeps typed integers, which exrheader and Nuke show as numbers.
    if (format == "exr" && (name == "wingbeat:frame" || name == "wingbeat:spp"))
      spec.attribute(name, std::stoi(text));
    else
      spec.attribute(name, text);
  }
  // TIFF and JPEG drop attributes they have no tag for; their description
  // (ImageDescription, the JPEG comment) carries the fields as name=value lines.
  if ((format == "tif" || format == "jpg") && !fields.empty()) {
    std::string description;
    for (const auto& [name, text] : fields) description += name + "=" + text + "\n";
    spec.attribute("ImageDescription", description);
  }
}

// Interleaved pixels in the type the OIIO writer is given; one of the
// vectors is filled.
struct Encoded {
  OIIO::ImageSpec spec;
  OIIO::TypeDesc type;
  std::vector<float> f32;
  std::vector<std::uint16_t> u16;
  std::vector<std::uint8_t> u8;
  const void* data() const {
    if (type == OIIO::TypeDesc::FLOAT) return f32.data();
    if (type == OIIO::TypeDesc::UINT16) return u16.data();
    return u8.data();
  }
  void push(float v) { f32.push_back(v); }
  void push(std::uint16_t v) { u16.push_back(v); }
  void push(std::uint8_t v) { u8.push_back(v); }
};

Encoded encode_exr(const FrameImage& image) {
  std::vector<std::string> names = {"R", "G", "B", "A"};
  std::vector<OIIO::TypeDesc> formats(4, OIIO::TypeDesc::HALF);
  const bool has_z = !image.depth.empty(), has_n = !image.normal.empty(),
             has_id = !image.id.empty();
  int z_channel = -1;
  if (has_z) {
    z_channel = int(names.size());
    names.push_back("Z");
    formats.push_back(OIIO::TypeDesc::FLOAT);  // half would band distances past 2048
  }
  if (has_n) {
    // Blender's pass name and axes (its multilayer reader makes "Normal" a
    // pass of X Y Z); Nuke shows the layer as Normal.X/Y/Z. docs/compositing.md
    for (const char* c : {"Normal.X", "Normal.Y", "Normal.Z"}) names.push_back(c);
    formats.insert(formats.end(), 3, OIIO::TypeDesc::HALF);
  }
  if (has_id) {
    names.push_back("id");
    formats.push_back(OIIO::TypeDesc::FLOAT);  // ids must stay exact integers
  }
  const bool has_motion = !image.motion.empty();
  if (has_motion) {
    // Nuke's reserved motion channels (its VectorBlur reads them as they are).
    // Half: 1/1024 px below 1 px of motion, 1/32 px at 32 px, a quarter of the size of float.
    for (const char* c : {"forward.u", "forward.v", "backward.u", "backward.v"}) names.push_back(c);
    formats.insert(formats.end(), 4, OIIO::TypeDesc::HALF);
  }
  // Cryptomatte: <name>00.R = ID rank 0, .G its coverage, .B ID rank 1, .A
  // its coverage, <name>01 ranks 2 and 3, ...; 32-bit floats (the IDs are
  // hash bits).
  std::size_t crypto_channels = 0;
  for (const CryptomatteLayer& c : image.cryptomatte) {
    const int layers = (c.ranks + 1) / 2;
    for (int l = 0; l < layers; ++l) {
      char index[16];
      std::snprintf(index, sizeof index, "%02d", l);
      for (const char* rgba : {".R", ".G", ".B", ".A"}) names.push_back(c.name + index + rgba);
    }
    crypto_channels += 4 * std::size_t(layers);
  }
  formats.insert(formats.end(), crypto_channels, OIIO::TypeDesc::FLOAT);

  Encoded e;
  e.spec = OIIO::ImageSpec(image.width, image.height, int(names.size()), OIIO::TypeDesc::HALF);
  e.spec.channelnames = names;
  e.spec.channelformats = formats;
  e.spec.alpha_channel = 3;
  e.spec.z_channel = z_channel;
  e.spec.attribute("compression", "zip");
  // Scene-linear Rec.709 / sRGB primaries, D65 white (x, y of R, G, B, white).
  static const float kRec709[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
  e.spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8), kRec709);
  // Given as float; OIIO converts each channel to its own format above.
  e.type = OIIO::TypeDesc::FLOAT;
  e.f32.reserve(image.pixel_count() * names.size());
  for (std::size_t i = 0; i < image.pixel_count(); ++i) {
    for (int c = 0; c < 4; ++c) e.push(image.rgba[4 * i + std::size_t(c)]);
    if (has_z) e.push(image.depth[i]);
    if (has_n)
      for (int c = 0; c < 3; ++c) e.push(image.normal[i][c]);
    if (has_id) e.push(image.id[i]);
    if (has_motion)
      for (int c = 0; c < 4; ++c) e.push(image.motion[4 * i + std::size_t(c)]);
    for (const CryptomatteLayer& c : image.cryptomatte) {
      const std::size_t per = 2 * std::size_t(c.ranks);
      const float* v = &c.values[i * per];
      for (std::size_t k = 0; k < per; ++k) e.push(v[k]);
      if (c.ranks % 2) e.push(0.0f), e.push(0.0f);  // the last layer's unused rank
    }
  }
  add_cryptomatte(e.spec, image.cryptomatte);
  return e;
}

// 8- or 16-bit through an OpenColorIO view: un-premultiplied as below, the
// whole image transformed at once, then quantised.
template <typename T>
Encoded encode_display(const FrameImage& image, bool alpha, OIIO::TypeDesc type,
                       T (*quantize)(float), const DisplayTransform& display) {
  const int channels = alpha ? 4 : 3;
  Encoded e;
  e.spec = OIIO::ImageSpec(image.width, image.height, channels, type);
  e.spec.attribute("oiio:ColorSpace", "sRGB");  // display-referred, for an sRGB display
  if (alpha) {
    e.spec.alpha_channel = 3;
    e.spec.attribute("oiio:UnassociatedAlpha", 1);
  }
  e.type = type;
  std::vector<float> rgb(3 * image.pixel_count());
  std::vector<float> alphas(image.pixel_count());
  for (std::size_t i = 0; i < image.pixel_count(); ++i) {
    const float* p = &image.rgba[4 * i];
    const float a = p[3] > 0.0f ? std::min(p[3], 1.0f) : 0.0f;
    alphas[i] = a;
    for (std::size_t c = 0; c < 3; ++c)
      rgb[3 * i + c] = alpha ? (a > 0.0f ? p[c] / a : 0.0f) : p[c];
  }
  display.apply(rgb.data(), image.pixel_count());
  for (std::size_t i = 0; i < image.pixel_count(); ++i) {
    for (std::size_t c = 0; c < 3; ++c) e.push(quantize(rgb[3 * i + c]));
    if (alpha) e.push(quantize(alphas[i]));
  }
  return e;
}

// 8- or 16-bit sRGB. Un-premultiplies so that a viewer compositing the file
// with its (unassociated) alpha gets the film's colour back.
template <typename T>
Encoded encode_srgb(const FrameImage& image, bool alpha, OIIO::TypeDesc type, T (*quantize)(float),
                    const DisplayTransform* display) {
  if (display && !display->exact_srgb())
    return encode_display(image, alpha, type, quantize, *display);
  const int channels = alpha ? 4 : 3;
  Encoded e;
  e.spec = OIIO::ImageSpec(image.width, image.height, channels, type);
  e.spec.attribute("oiio:ColorSpace", "sRGB");
  if (alpha) {
    e.spec.alpha_channel = 3;
    // Our values are already un-premultiplied; without this OIIO would divide again.
    e.spec.attribute("oiio:UnassociatedAlpha", 1);
  }
  e.type = type;
  for (std::size_t i = 0; i < image.pixel_count(); ++i) {
    const float* p = &image.rgba[4 * i];
    const float a = p[3] > 0.0f ? std::min(p[3], 1.0f) : 0.0f;
    for (int c = 0; c < 3; ++c) {
      float v = p[c];
      if (alpha) v = a > 0.0f ? v / a : 0.0f;
      e.push(quantize(srgb_encode(v)));
    }
    if (alpha) e.push(quantize(a));
  }
  return e;
}

Encoded encode(const std::string& format, const FrameImage& image, const WriteOptions& options) {
  if (format == "exr") return encode_exr(image);
  if (format == "png") {
    Encoded e =
        encode_srgb(image, options.alpha, OIIO::TypeDesc::UINT8, quantize8, options.display);
    // Chosen for speed (docs/performance.md has the table): on the default
    // clip's frame, zlib level 1 without row filters takes 15 ms of one core
    // for 448 kB where OIIO's default (level 6, adaptive filters) takes
    // 117 ms for 410 kB. Rendered frames are smooth, so filtering rows
    // gains little.
    e.spec.attribute("png:compressionLevel", kPngCompressionLevel);
    e.spec.attribute("png:filter", kPngFilterNone);
    return e;
  }
  if (format == "tif") {
    Encoded e =
        encode_srgb(image, options.alpha, OIIO::TypeDesc::UINT16, quantize16, options.display);
    e.spec.attribute("compression", "zip");
    return e;
  }
  Encoded e = encode_srgb(image, false, OIIO::TypeDesc::UINT8, quantize8, options.display);
  e.spec.attribute("Compression", "jpeg:95");
  return e;
}

// Encodes into memory so that every byte reaching the disk goes through our
// own checked write(), whatever the format library does with its I/O errors.
std::vector<unsigned char> encode_in_memory(const std::string& path, const std::string& format,
                                            const Encoded& e) {
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(plugin_for(format), &proxy);
  if (!out) fail(path, "OpenImageIO has no " + format + " writer: " + OIIO::geterror());
  if (!out->open(path, e.spec)) fail(path, out->geterror());
  if (!out->write_image(e.type, e.data())) fail(path, out->geterror());
  if (!out->close()) fail(path, out->geterror());
  if (out->has_error()) fail(path, out->geterror());
  if (bytes.empty()) fail(path, "the " + format + " writer produced no data");
  return bytes;
}

// OIIO 2.4.7's TIFF writer misplaces the image directory when it writes
// through an IOProxy, so TIFF goes to the temporary file directly. Its write
// errors may go unseen there, so the file must read back whole before it is
// renamed into place.
void write_through_oiio(const std::string& path, const std::string& temp, const std::string& format,
                        const Encoded& e) {
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(plugin_for(format));
  if (!out) fail(path, "OpenImageIO has no " + format + " writer: " + OIIO::geterror());
  if (!out->open(temp, e.spec)) fail(path, out->geterror());
  if (!out->write_image(e.type, e.data())) fail(path, out->geterror());
  if (!out->close()) fail(path, out->geterror());
  if (out->has_error()) fail(path, out->geterror());
  if (!frame_is_complete(temp)) fail(path, "the written " + format + " file does not read back");
}

}  // namespace

void write_frame(const std::string& path, const FrameImage& image, const FrameMetadata& metadata,
                 const WriteOptions& options) {
  const std::optional<std::string> format = output_format(path);
  if (!format) fail(path, "unknown image format (use .exr, .png, .tif, .tiff, .jpg or .jpeg)");
  check_sizes(path, image);
  Encoded e = encode(*format, image, options);
  add_metadata(e.spec, *format, metadata);
  if (*format == "tif") {
    write_atomically(
        path, [&](const std::string& temp, int) { write_through_oiio(path, temp, *format, e); });
    return;
  }
  write_file_atomically(path, encode_in_memory(path, *format, e));
}

}  // namespace wingbeat::image
