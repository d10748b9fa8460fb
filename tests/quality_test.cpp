// Image quality against converged renders: the filtered ground at the horizon.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <string>

#include "render/ground_texture.h"
#include "render/renderer.h"
#include "scene/scene.h"

using namespace wingbeat;

namespace {

std::string source_path(const std::string& rel) {
  return std::string(WINGBEAT_SOURCE_DIR) + "/" + rel;
}

// The frame: fig5_2_natural frame 20 at 480×270.
scene::SceneDesc horizon_scene(int spp) {
  scene::SceneDesc sc = scene::load_scene(source_path("scenes/fig5_2_natural.toml"));
  sc.render.width = 480;
  sc.render.height = 270;
  sc.render.spp = spp;
  return sc;
}

constexpr int kFrame = 20;
constexpr int kBand = 32;  // rows below the horizon

// The film row of the ground plane's horizon (eye level, infinitely far).
int horizon_row(const render::Renderer& r, int width, int height) {
  const render::Camera cam = r.camera_for_frame(kFrame);
  const glm::dvec3 flat = glm::normalize(glm::dvec3(cam.forward.x, 0, cam.forward.z));
  glm::dvec2 px;
  EXPECT_TRUE(cam.project(cam.position + 1e7 * flat, width, height, px));
  return static_cast<int>(std::floor(px.y));
}

bool sees_only_ground(const image::FrameImage& img, size_t i) {
  return img.normal[i] == glm::vec3(0, 1, 0);  // every sample's nearest hit was the ground
}

struct BandError {
  double ground = 0, all = 0;  // RMS over R, G, B: ground-only pixels, and every pixel
  size_t ground_pixels = 0;
};

BandError band_error(const image::FrameImage& a, const image::FrameImage& ref, int y0) {
  double se_ground = 0, se_all = 0;
  size_t n_ground = 0, n_all = 0;
  for (int y = y0; y < y0 + kBand; ++y)
    for (int x = 0; x < a.width; ++x) {
      const size_t i = static_cast<size_t>(y) * a.width + x;
      double se = 0;
      for (int c = 0; c < 3; ++c) {
        const double d = double(a.rgba[4 * i + c]) - ref.rgba[4 * i + c];
        se += d * d;
      }
      se_all += se, n_all += 3;
      if (sees_only_ground(a, i) && sees_only_ground(ref, i)) se_ground += se, n_ground += 3;
    }
  return {std::sqrt(se_ground / double(n_ground)), std::sqrt(se_all / double(n_all)), n_ground / 3};
}

}  // namespace

// The closed form against a numerical average of the square wave.
TEST(GroundTexture, OddFractionIsTheBoxAverageOfTheSquareWave) {
  for (double x : {-3.7, -1.0, -0.2, 0.0, 0.3, 0.99, 1.5, 2.25, 17.1})
    for (double r : {0.0, 0.01, 0.3, 0.5, 1.0, 1.7, 6.3}) {
      double expect;
      if (r == 0) {
        expect = (static_cast<long long>(std::floor(x)) & 1) ? 1 : 0;
      } else {
        const int n = 200000;
        double odd = 0;
        for (int k = 0; k < n; ++k) {
          const double t = x - r + 2 * r * (k + 0.5) / n;
          odd += (static_cast<long long>(std::floor(t)) & 1) ? 1 : 0;
        }
        expect = odd / n;
      }
      EXPECT_NEAR(render::odd_fraction(x, r), expect, 1e-4) << "x " << x << " r " << r;
    }
  EXPECT_EQ(render::odd_fraction(3.2, std::numeric_limits<double>::infinity()), 0.5);
}

// The target: the band just below the horizon at 16 spp within RMS
// 0.004 of a 1024-spp render of the same frame (unfiltered: 0.0069 on the
// ground, the full band 0.0083 with the bird and route in it).
TEST(Quality, GroundBelowTheHorizonAt16SppIsWithin0_004Of1024Spp) {
  render::Renderer fast(horizon_scene(16)), converged(horizon_scene(1024));
  render::FrameTiming t;
  const image::FrameImage a = fast.render_frame(kFrame, t);
  const image::FrameImage ref = converged.render_frame(kFrame, t);
  const int y0 = horizon_row(fast, a.width, a.height) + 1;
  ASSERT_GT(y0, 10);
  ASSERT_LT(y0 + kBand, a.height);
  const BandError e = band_error(a, ref, y0);
  std::printf("horizon row %d, band rows %d-%d: ground RMS %.5f over %zu pixels, all RMS %.5f\n",
              y0 - 1, y0, y0 + kBand - 1, e.ground, e.ground_pixels, e.all);
  EXPECT_GT(e.ground_pixels, size_t(kBand * a.width / 3));  // the band is mostly ground
  EXPECT_LT(e.ground, 0.004);
}
