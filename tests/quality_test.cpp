// Image quality: the filtered ground at the horizon against a converged
// render, the pixel filter's distribution, edge width and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <string>
#include <vector>

#include "render/ground_texture.h"
#include "render/pixel_filter.h"
#include "render/renderer.h"
#include "render_support.h"
#include "scene/scene.h"

using namespace wingbeat;
using wingbeat::testing::expect_same_with_1_and_2_threads;

namespace {

std::string source_path(const std::string& rel) {
  return std::string(WINGBEAT_SOURCE_DIR) + "/" + rel;
}

// The frame: fig5_2_natural frame 20 at 480×270, under the lights
// the issue measured it in (sun 2, sky 0.5): its RMS targets are absolute,
// and the scene's physical levels (sun 4) make every value 1.6 times larger.
scene::SceneDesc horizon_scene(int spp) {
  scene::SceneDesc sc = scene::load_scene(source_path("scenes/fig5_2_natural.toml"));
  sc.sun.intensity = 2.0;
  sc.sky.intensity = 0.5;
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

using Filter = scene::RenderDesc::Filter;

// A level camera 1 m over a plain sunlit ground, no sky: the horizon is a
// straight edge from black (above) to the ground's constant radiance (below).
// The bird flies far behind the camera.
scene::SceneDesc horizon_edge_scene(Filter filter, int spp) {
  scene::SceneDesc sc;
  sc.path = "test";
  sc.name = "test";
  sc.clip = {24, 24};
  motion::FlightDesc d;
  d.species = *motion::find_species("gull");
  d.model = motion::Model::Natural;
  d.route_points = {{-10, 5, -200}, {-3, 5, -200}, {3, 5, -200}, {10, 5, -200}};
  d.speed_mps = 12;
  sc.birds = {d};
  sc.bird_names = {"b"};
  sc.camera.mode = scene::CameraDesc::Mode::Fixed;
  sc.camera.position = {0, 1, 0};
  sc.camera.look_at = {0, 0.93, 100};  // the horizon a little above the middle row
  sc.camera.fov_rad = 40 * scene::kRadiansPerDegree;
  sc.render.width = 48;
  sc.render.height = 40;
  sc.render.spp = spp;
  sc.render.shutter = 0;
  sc.render.filter = filter;
  sc.ground.kind = scene::GroundDesc::Kind::Plain;
  sc.sky.kind = scene::SkyDesc::Kind::None;
  return sc;
}

// The ground's share of each row: the column-averaged green over the bottom
// row's (the ground's radiance is constant below the horizon to 1 %).
std::vector<double> edge_profile(const image::FrameImage& img) {
  std::vector<double> row(img.height, 0.0);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) row[y] += img.rgba[4 * (size_t(y) * img.width + x) + 1];
    row[y] /= img.width;
  }
  const double full = row[img.height - 1];
  for (double& v : row) v /= full;
  return row;
}

// The filter's one-axis mass below offset d (its cumulative distribution).
double filter_cdf(Filter f, double d) {
  const double r = render::filter_radius(f);
  const int n = 20000;
  double below = 0, all = 0;
  for (int i = 0; i < n; ++i) {
    const double x = -r + 2 * r * (i + 0.5) / n, v = render::filter_value(f, x);
    all += v;
    if (x < d) below += v;
  }
  return below / all;
}

// The distance between the filter's 10 % and 90 % quantiles: how far an
// edge spreads from 10 % to 90 % through a film with this filter.
double filter_width_10_90(Filter f) {
  const auto quantile = [&](double q) {  // by bisection: the CDF rises monotonically
    double lo = -render::filter_radius(f), hi = render::filter_radius(f);
    for (int i = 0; i < 30; ++i) {
      const double mid = (lo + hi) / 2;
      (filter_cdf(f, mid) < q ? lo : hi) = mid;
    }
    return (lo + hi) / 2;
  };
  return quantile(0.9) - quantile(0.1);
}

}  // namespace

// filter_sample's positions are distributed as the filter: a histogram of
// many against the filter's own mass per bin.
TEST(PixelFilter, SamplesAreDistributedAsTheFilter) {
  for (Filter f : {Filter::Gaussian, Filter::BlackmanHarris}) {
    const double r = render::filter_radius(f);
    constexpr int kBins = 30, kN = 300000;
    std::vector<double> hist(kBins, 0.0), mass(kBins, 0.0);
    for (int i = 0; i < kN; ++i) {
      const glm::vec2 p = render::filter_sample(f, {float((i + 0.5) / kN), 0.5f});
      const double off = p.x - 0.5;
      ASSERT_GE(off, -r);
      ASSERT_LT(off, r);
      hist[std::min(kBins - 1, int((off + r) / (2 * r) * kBins))] += 1.0 / kN;
    }
    double total = 0;
    for (int b = 0; b < kBins; ++b)
      for (int k = 0; k < 100; ++k)
        mass[b] += render::filter_value(f, -r + 2 * r * (b + (k + 0.5) / 100) / kBins);
    for (double m : mass) total += m;
    for (int b = 0; b < kBins; ++b) EXPECT_NEAR(hist[b], mass[b] / total, 2e-3) << "bin " << b;
  }
  // The box is the jitter itself, to the bit (today's images).
  EXPECT_EQ(render::filter_sample(Filter::Box, {0.25f, 0.75f}), glm::vec2(0.25f, 0.75f));
}

// An edge through the film spreads as the filter says: row y's share of the
// ground is the filter's mass beyond the edge, P(y + ½ + offset > edge),
// measured on the horizon of a real render (256 spp), and the filter's 10–90 %
// widths are 0.80 px (box), 1.25 px (Gaussian), 1.08 px (Blackman–Harris).
TEST(PixelFilter, AnEdgeSpreadsAsTheFilterSays) {
  EXPECT_NEAR(filter_width_10_90(Filter::Box), 0.8, 0.01);
  EXPECT_NEAR(filter_width_10_90(Filter::Gaussian), 1.25, 0.01);
  EXPECT_NEAR(filter_width_10_90(Filter::BlackmanHarris), 1.08, 0.01);
  for (Filter f : {Filter::Box, Filter::Gaussian, Filter::BlackmanHarris}) {
    render::Renderer r(horizon_edge_scene(f, 256));
    render::FrameTiming t;
    const std::vector<double> row = edge_profile(r.render_frame(1, t));
    const render::Camera cam = r.camera_for_frame(1);
    glm::dvec2 px;
    ASSERT_TRUE(cam.project(cam.position + glm::dvec3(0, 0, 1e7), 48, 40, px));
    double worst = 0, worst_as_box = 0;
    for (int y = 0; y < int(row.size()); ++y) {
      const double d = px.y - (y + 0.5);  // the edge's offset from the row's centre
      worst = std::max(worst, std::abs(row[y] - (1 - filter_cdf(f, d))));
      worst_as_box = std::max(worst_as_box, std::abs(row[y] - (1 - filter_cdf(Filter::Box, d))));
    }
    std::printf(
        "filter %d: edge at row %.3f, worst row off the filter's response %.4f, off the "
        "box's %.4f\n",
        int(f), px.y, worst, worst_as_box);
    EXPECT_LT(worst, 0.02);
    if (f != Filter::Box) {
      EXPECT_GT(worst_as_box, 0.05);  // and visibly not a box
    }
  }
}

// Samples reach into neighbouring pixels (and tiles) without being shared:
// 1 and 2 threads still give the same bytes, with every filter.
TEST(PixelFilter, ThreadCountDoesNotChangeABit) {
  for (Filter f : {Filter::Box, Filter::Gaussian, Filter::BlackmanHarris}) {
    scene::SceneDesc sc = horizon_scene(4);
    sc.render.width = 160;
    sc.render.height = 90;
    sc.render.filter = f;
    SCOPED_TRACE("filter " + std::to_string(int(f)));
    expect_same_with_1_and_2_threads(sc, kFrame);
  }
}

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
// 0.004 of a 1024-spp render of the same frame (with the box pixel filter:
// 0.00714 on the ground unfiltered, 0.00205 filtered; the default
// Blackman–Harris filter 0.00287; docs/image-quality.md).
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

namespace {

double rms(const image::FrameImage& a, const image::FrameImage& ref) {
  double se = 0;
  for (size_t i = 0; i < a.pixel_count(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double d = double(a.rgba[4 * i + c]) - ref.rgba[4 * i + c];
      se += d * d;
    }
  return std::sqrt(se / double(3 * a.pixel_count()));
}

scene::SceneDesc adaptive_scene(int spp, double threshold) {
  scene::SceneDesc sc = horizon_scene(spp);
  sc.render.width = 160;
  sc.render.height = 90;
  sc.render.noise_threshold = threshold;
  sc.render.min_spp = 16;
  return sc;
}

}  // namespace

// Adaptive sampling reaches the error of 64 fixed samples per pixel, against
// a 1024-spp render, with fewer camera samples (counted, not timed).
TEST(Adaptive, ReachesTheFixedSppErrorWithFewerSamples) {
  render::FrameTiming t;
  const image::FrameImage ref = render::Renderer(adaptive_scene(1024, 0)).render_frame(kFrame, t);
  const image::FrameImage fixed = render::Renderer(adaptive_scene(64, 0)).render_frame(kFrame, t);
  const double fixed_samples = t.integrate.samples, fixed_rms = rms(fixed, ref);
  EXPECT_EQ(fixed_samples, 64.0 * 160 * 90);
  // Threshold 0.0125, 16 to 256 spp: RMS 0.00160 with 662,848 samples
  // against 0.00172 with 921,600 (72 %); 0.04 stops too early (0.00329).
  const image::FrameImage a = render::Renderer(adaptive_scene(256, 0.0125)).render_frame(kFrame, t);
  const double samples = t.integrate.samples, error = rms(a, ref);
  std::printf("adaptive: RMS %.5f with %.0f samples; fixed 64 spp: RMS %.5f with %.0f\n", error,
              samples, fixed_rms, fixed_samples);
  EXPECT_LE(error, fixed_rms);
  EXPECT_LT(samples, 0.8 * fixed_samples);
  EXPECT_GE(samples, 16.0 * 160 * 90);  // every pixel took its first batch
  // The AOVs are still there: the bird's ID as in the fixed render.
  size_t bird = 0, bird_fixed = 0;
  for (size_t i = 0; i < a.pixel_count(); ++i) bird += a.id[i] > 0, bird_fixed += fixed.id[i] > 0;
  EXPECT_GT(bird, 0u);
  EXPECT_NEAR(double(bird), double(bird_fixed), 0.05 * double(bird_fixed));
}

// Each pixel's stopping depends on its own samples only: 1 and 2 threads
// give the same bytes.
TEST(Adaptive, ThreadCountDoesNotChangeABit) {
  expect_same_with_1_and_2_threads(adaptive_scene(64, 0.02), kFrame);
}
