// Colour management (docs/colour.md): the built-in standard view is today's
// exact sRGB writer, the project config's views through OpenColorIO, the
// filmic shoulder on a white gull under a strong sun, and the EXR header.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "frames/display_transform.h"
#include "frames/frame_writer.h"
#include "frames/srgb.h"
#include "render/renderer.h"
#include "scene/scene.h"

using namespace wingbeat;
namespace fs = std::filesystem;

namespace {

std::string scratch(const std::string& name) {
  const char* env = std::getenv("WINGBEAT_TEST_TMP");
  const fs::path dir = fs::path(env ? env : fs::temp_directory_path().string()) / "colour_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

std::vector<char> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::uint8_t> read_rgb8(const std::string& path, int& w, int& h) {
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << path;
  const OIIO::ImageSpec& spec = in->spec();
  w = spec.width, h = spec.height;
  std::vector<std::uint8_t> px(std::size_t(w) * std::size_t(h) * std::size_t(spec.nchannels));
  EXPECT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data(), 3));
  px.resize(std::size_t(w) * std::size_t(h) * 3);
  return px;
}

// A linear ramp 0 … 1.25 in 1/4096 steps, one value per pixel in all three
// channels, opaque, plus the film's oddities: negative, NaN and infinite.
image::FrameImage ramp() {
  std::vector<float> values;
  for (int i = 0; i <= 5120; ++i) values.push_back(float(i) / 4096.0f);
  for (float v :
       {-0.5f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()})
    values.push_back(v);
  image::FrameImage img;
  img.width = int(values.size());
  img.height = 1;
  for (float v : values) img.rgba.insert(img.rgba.end(), {v, v, v, 1.0f});
  return img;
}

image::DisplayTransform project_view(const std::string& view, bool through_ocio = false,
                                     const std::string& look = "") {
  image::DisplayChoice c;
  if (through_ocio) c.config_path = image::project_ocio_config();  // not the built-in path
  c.view = view;
  c.look = look;
  return image::DisplayTransform::make(c);
}

// The tone curve tools/make-filmic-lut.py samples (knee 0.4).
double filmic_curve(double x) {
  const double k = 0.4;
  return x <= k ? x : k + (1 - k) * (1 - std::exp(-(x - k) / (1 - k)));
}

}  // namespace

TEST(Colour, StandardViewEncodesARampExactlyAsTheSrgbWriter) {
  const image::FrameImage img = ramp();
  const image::DisplayTransform standard = project_view("standard");
  ASSERT_TRUE(standard.exact_srgb());
  image::WriteOptions opts;
  opts.alpha = false;
  const std::string before = scratch("ramp_writer.png"), after = scratch("ramp_standard.png");
  image::write_frame(before, img, {}, opts);
  opts.display = &standard;
  image::write_frame(after, img, {}, opts);
  EXPECT_EQ(bytes_of(before), bytes_of(after));  // the whole file, byte for byte
  int w = 0, h = 0;
  const std::vector<std::uint8_t> px = read_rgb8(after, w, h);
  ASSERT_EQ(w, img.width);
  for (int i = 0; i < w; ++i)
    ASSERT_EQ(px[3 * std::size_t(i)],
              image::quantize8(image::srgb_encode(img.rgba[4 * std::size_t(i)])))
        << "ramp value " << img.rgba[4 * std::size_t(i)];
  EXPECT_EQ(px[3 * std::size_t(w - 2)], 0);    // NaN: black
  EXPECT_EQ(px[3 * std::size_t(w - 1)], 255);  // +inf: white
}

TEST(Colour, ProjectConfigStandardThroughOcioMatchesTheSrgbCurve) {
  // The config's own standard view (for tools that read the config, not
  // wingbeat) is the same curve: within one 8-bit code value over the ramp.
  const image::DisplayTransform ocio = project_view("standard", true);
  ASSERT_FALSE(ocio.exact_srgb());
  std::vector<float> rgb;
  for (int i = 0; i <= 4096; ++i) rgb.insert(rgb.end(), 3, float(i) / 4096.0f);
  std::vector<float> expected = rgb;
  ocio.apply(rgb.data(), 4097);
  int worst = 0;
  for (std::size_t i = 0; i < rgb.size(); ++i)
    worst = std::max(worst, std::abs(int(image::quantize8(rgb[i])) -
                                     int(image::quantize8(image::srgb_encode(expected[i])))));
  EXPECT_LE(worst, 1);
}

TEST(Colour, FilmicFollowsItsDocumentedCurve) {
  const image::DisplayTransform filmic = project_view("filmic");
  std::vector<float> xs = {0.0f, 0.05f, 0.18f, 0.4f, 0.6f, 1.0f, 2.0f, 4.0f, 8.0f, 30.0f};
  std::vector<float> rgb;
  for (float x : xs) rgb.insert(rgb.end(), 3, x);
  filmic.apply(rgb.data(), xs.size());
  float last = -1.0f;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double want = image::srgb_encode(float(filmic_curve(xs[i])));
    EXPECT_NEAR(rgb[3 * i], want, 2e-3) << "scene-linear " << xs[i];
    EXPECT_GT(rgb[3 * i], last) << "not increasing at " << xs[i];
    EXPECT_LT(rgb[3 * i], 1.0f) << "reaches display white at " << xs[i];
    last = rgb[3 * i];
  }
  // Mid grey and below pass unchanged: the shoulder starts at the knee.
  EXPECT_NEAR(rgb[3 * 2], image::srgb_encode(0.18f), 1e-3);
}

TEST(Colour, LookAppliesBeforeTheView) {
  const image::DisplayTransform plus = project_view("standard", false, "plus one stop");
  ASSERT_FALSE(plus.exact_srgb());
  std::vector<float> rgb = {0.05f, 0.1f, 0.2f};
  plus.apply(rgb.data(), 1);
  EXPECT_NEAR(rgb[0], image::srgb_encode(0.1f), 2e-3);
  EXPECT_NEAR(rgb[1], image::srgb_encode(0.2f), 2e-3);
  EXPECT_NEAR(rgb[2], image::srgb_encode(0.4f), 2e-3);
}

TEST(Colour, UnknownViewOrLookNamesWhatTheConfigOffers) {
  try {
    (void)project_view("log");
    FAIL() << "no error for an unknown view";
  } catch (const image::DisplayTransformError& e) {
    EXPECT_NE(std::string(e.what()).find("\"standard\", \"filmic\""), std::string::npos)
        << e.what();
  }
  try {
    (void)project_view("standard", false, "sepia");
    FAIL() << "no error for an unknown look";
  } catch (const image::DisplayTransformError& e) {
    EXPECT_NE(std::string(e.what()).find("\"plus one stop\""), std::string::npos) << e.what();
  }
}

// The test: the turntable gull (white and pale grey plumage) under a
// sun of 6 and the scenes' sky of 0.5. Standard clips much of it to display
// white; filmic keeps ≥ 95 % of its pixels below (no channel at 255).
TEST(Colour, FilmicKeepsAWhiteGullUnderASunOfSixBelowDisplayWhite) {
  scene::SceneDesc sc =
      scene::load_scene(std::string(WINGBEAT_SOURCE_DIR) + "/scenes/turntable_gull.toml");
  sc.sun.intensity = 6.0;
  sc.render.width = 320;
  sc.render.height = 180;
  render::Renderer r(sc);
  render::FrameTiming timing;
  const image::FrameImage img = r.render_frame(1, timing);

  auto clipped_share = [&](const std::string& view) {
    const image::DisplayTransform t = project_view(view);
    image::WriteOptions opts;
    opts.alpha = false;
    opts.display = &t;
    const std::string path = scratch("gull_sun6_" + view + ".png");
    image::write_frame(path, img, {}, opts);
    int w = 0, h = 0;
    const std::vector<std::uint8_t> px = read_rgb8(path, w, h);
    std::size_t bird = 0, white = 0;
    for (std::size_t i = 0; i < img.pixel_count(); ++i) {
      if (img.id[i] <= 0.0f) continue;
      ++bird;
      if (std::max({px[3 * i], px[3 * i + 1], px[3 * i + 2]}) == 255) ++white;
    }
    EXPECT_GT(bird, 1000u);
    std::printf("%s: %zu of %zu gull pixels at display white (%.1f %%)\n", view.c_str(), white,
                bird, 100.0 * double(white) / double(bird));
    return double(white) / double(bird);
  };
  const double standard = clipped_share("standard");
  const double filmic = clipped_share("filmic");
  EXPECT_GT(standard, 0.2);  // the sun of 6 does burn the gull out in standard
  EXPECT_LE(filmic, 0.05);
}

TEST(Colour, ExrStaysLinearWithRec709Chromaticities) {
  const image::FrameImage img = ramp();
  const image::DisplayTransform filmic = project_view("filmic");
  image::WriteOptions opts;
  opts.display = &filmic;  // ignored by EXR
  const std::string path = scratch("ramp.exr");
  image::write_frame(path, img, {}, opts);
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  const OIIO::ParamValue* c = in->spec().find_attribute("chromaticities");
  ASSERT_TRUE(c);
  ASSERT_EQ(c->type(), OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8));
  const float* xy = static_cast<const float*>(c->data());
  const float rec709[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
  for (int i = 0; i < 8; ++i) EXPECT_FLOAT_EQ(xy[i], rec709[i]);
  std::vector<float> px(std::size_t(in->spec().width) * 4);
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px.data()));
  EXPECT_NEAR(px[4 * 4096], 1.0f, 1e-3);   // scene-linear 1.0, not tone-mapped
  EXPECT_NEAR(px[4 * 5120], 1.25f, 1e-3);  // above 1 kept
}
