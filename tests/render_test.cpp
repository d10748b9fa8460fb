// Renderer tests: birds where the forward kinematics put them, shadows away
// from the sun, thread-count independence, AOVs, motion blur.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <glm/geometric.hpp>
#include <numbers>

#include "frames/frame_reader.h"
#include "frames/frame_writer.h"
#include "render/ground_texture.h"
#include "render/part_ids.h"
#include "render/renderer.h"
#include "render/sample_rays.h"
#include "render/vector_libm.h"
#include "render_support.h"

using namespace wingbeat;
using wingbeat::testing::expect_same_with_1_and_2_threads;

namespace {

// A gull flying straight along +X at 5 m height, seen from the side.
scene::SceneDesc side_view(const char* species = "gull", int spp = 4) {
  scene::SceneDesc sc;
  sc.path = "test";
  sc.name = "test";
  sc.clip = {24, 24};
  motion::FlightDesc d;
  d.species = *motion::find_species(species);
  d.model = motion::Model::Natural;
  d.route_points = {{-10, 5, 0}, {-3, 5, 0}, {3, 5, 0}, {10, 5, 0}};
  d.speed_mps = 12;
  sc.birds = {d};
  sc.bird_names = {"b"};
  sc.camera.mode = scene::CameraDesc::Mode::Fixed;
  sc.camera.position = {0, 5.5, 4};
  sc.camera.look_at = {0, 5, 0};
  sc.camera.fov_rad = 40 * scene::kRadiansPerDegree;
  sc.render.width = 160;
  sc.render.height = 90;
  sc.render.spp = spp;
  sc.render.shutter = 0;
  sc.ground.kind = scene::GroundDesc::Kind::Plain;
  return sc;
}

// The frame at which the bird is at x = 0 (route is 20 m at 12 m/s).
int centre_frame(const scene::SceneDesc& sc) {
  return static_cast<int>(std::lround(10.0 / 12.0 * sc.clip.fps)) + 1;
}

float id_at(const image::FrameImage& img, glm::dvec2 px) {
  const int x = std::clamp(int(px.x), 0, img.width - 1),
            y = std::clamp(int(px.y), 0, img.height - 1);
  return img.id[size_t(y) * img.width + x];
}

float luminance(const image::FrameImage& img, int x, int y) {
  const size_t i = 4 * (size_t(y) * img.width + x);
  return 0.2126f * img.rgba[i] + 0.7152f * img.rgba[i + 1] + 0.0722f * img.rgba[i + 2];
}

}  // namespace

TEST(Render, BirdPixelsWhereTheForwardKinematicsProjectIt) {
  scene::SceneDesc sc = side_view();
  render::Renderer r(sc);
  const int frame = centre_frame(sc);
  render::FrameTiming t;
  const image::FrameImage img = r.render_frame(frame, t);
  const motion::Pose p = motion::pose(r.flights()[0], sc.clip.time_of_frame(frame));
  const render::Camera cam = r.camera_for_frame(frame);
  glm::dvec2 body;
  ASSERT_TRUE(cam.project(p.state.position, img.width, img.height, body));
  EXPECT_EQ(id_at(img, body), float(render::frame_id(0, motion::index(motion::Part::Body))));
  // Along each wing, halfway out on the hand wing, the pixel shows that wing.
  for (motion::Part part : {motion::Part::LeftArm2, motion::Part::RightArm2}) {
    const double len =
        sc.birds[0].species.rig.arm2_length * (part == motion::Part::LeftArm2 ? 0.5 : -0.5);
    const glm::dvec3 mid = p.part_to_world[motion::index(part)].apply({len, 0, 0});
    glm::dvec2 px;
    ASSERT_TRUE(cam.project(mid, img.width, img.height, px));
    // The hinge axis runs along the wing's leading edge, which is thin: look
    // within 2 px of the projected point for a wing pixel.
    float id = 0;
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) id = std::max(id, id_at(img, px + glm::dvec2(dx, dy)));
    EXPECT_GE(id, float(motion::index(motion::Part::LeftArm1) + 1))
        << motion::part_name(part);  // a wing part
  }
  // Where nothing is, the sky: top-left corner, no id, infinite depth, opaque sky.
  EXPECT_EQ(img.id[0], 0.0f);
  EXPECT_TRUE(std::isinf(img.depth[0]));
  EXPECT_FLOAT_EQ(img.rgba[3], 1.0f);
  EXPECT_GT(img.rgba[2], img.rgba[0]);  // blue sky
  for (float v : img.rgba) ASSERT_TRUE(std::isfinite(v));
}

TEST(Render, ShadowFallsOnTheGroundAwayFromTheSun) {
  scene::SceneDesc sc = side_view("buzzard", 8);
  sc.birds[0].route_points = {{-10, 1.5, 0}, {-3, 1.5, 0}, {3, 1.5, 0}, {10, 1.5, 0}};
  sc.sun.elevation_rad = 45 * scene::kRadiansPerDegree;
  sc.sun.azimuth_rad = 90 * scene::kRadiansPerDegree;  // sun towards +X
  sc.camera.position = {0, 9, 3};
  sc.camera.look_at = {0, 0, 0};
  sc.render.width = 200;
  sc.render.height = 200;
  render::Renderer r(sc);
  const int frame = centre_frame(sc);
  render::FrameTiming t;
  const image::FrameImage img = r.render_frame(frame, t);
  const motion::Pose p = motion::pose(r.flights()[0], sc.clip.time_of_frame(frame));
  const glm::dvec3 sun = sc.sun.direction();
  // The shadow of the body: from the bird away from the sun down to y = 0.
  const glm::dvec3 shadow = p.state.position - sun * (p.state.position.y / sun.y);
  const glm::dvec3 mirror = {2 * p.state.position.x - shadow.x, 0,
                             shadow.z};  // same spot, sun side
  ASSERT_LT(shadow.x, p.state.position.x);
  const render::Camera cam = r.camera_for_frame(frame);
  glm::dvec2 ps, pm;
  ASSERT_TRUE(cam.project(shadow, img.width, img.height, ps));
  ASSERT_TRUE(cam.project(mirror, img.width, img.height, pm));
  EXPECT_EQ(id_at(img, ps), 0.0f);  // ground there, not the bird
  const float dark = luminance(img, int(ps.x), int(ps.y)),
              lit = luminance(img, int(pm.x), int(pm.y));
  EXPECT_LT(dark, 0.6f * lit) << "shadow " << dark << " vs lit ground " << lit;
}

TEST(Render, ThreadCountDoesNotChangeABit) {
  scene::SceneDesc sc = side_view();
  sc.render.shutter = 0.5;
  expect_same_with_1_and_2_threads(sc, centre_frame(sc));
}

TEST(Render, ExrCarriesNamedAovsWithPlausibleValues) {
  scene::SceneDesc sc = side_view();
  render::Renderer r(sc);
  render::FrameTiming t;
  const image::FrameImage img = r.render_frame(centre_frame(sc), t);
  const std::filesystem::path dir =
      std::filesystem::path(std::getenv("WINGBEAT_TEST_TMP") ? std::getenv("WINGBEAT_TEST_TMP")
                                                             : "/tmp") /
      "render_exr";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "f.0001.exr").string();
  image::write_frame(path, img, {});
  const image::FrameImage back = image::read_frame(path);
  ASSERT_EQ(back.depth.size(), img.pixel_count());
  ASSERT_EQ(back.normal.size(), img.pixel_count());
  ASSERT_EQ(back.id.size(), img.pixel_count());
  // The ground recedes: depth grows from the bottom row upwards (column 5).
  float prev = 0;
  int increasing = 0, rows = 0;
  for (int y = img.height - 1; y >= 0; --y) {
    const float z = back.depth[size_t(y) * img.width + 5];
    if (!std::isfinite(z)) break;
    increasing += z > prev;
    prev = z;
    ++rows;
  }
  EXPECT_GT(rows, 10);
  EXPECT_EQ(increasing, rows);
  int hits = 0;
  for (size_t i = 0; i < img.pixel_count(); ++i)
    if (std::isfinite(back.depth[i])) {
      EXPECT_NEAR(glm::length(back.normal[i]), 1.0f, 2e-3f);
      ++hits;
    }
  EXPECT_GT(hits, 100);
}

TEST(Render, MotionBlurredWingsCoverMorePixels) {
  auto wing_pixels = [](double shutter) {
    scene::SceneDesc sc = side_view("sparrow", 8);
    sc.birds[0].route_points = {{-2, 5, 0}, {-0.5, 5, 0}, {0.5, 5, 0}, {2, 5, 0}};
    // Beating throughout (auto would bound: wings folded in some frames).
    sc.birds[0].flight_style = motion::FlightStyle::Flap;
    sc.render.shutter = shutter;
    // Frame the bird where it is at frame 9, from 0.8 m behind and above.
    const glm::dvec3 at =
        motion::pose(motion::plan(sc.birds[0], sc.clip), sc.clip.time_of_frame(9)).state.position;
    sc.camera.look_at = at;
    sc.camera.position = at + glm::dvec3(0, 0.5, 0.6);
    render::Renderer r(sc);
    render::FrameTiming t;
    const image::FrameImage img = r.render_frame(9, t);  // mid route, sparrow beating 14 Hz
    int n = 0;
    for (float id : img.id)
      n += id == float(motion::index(motion::Part::LeftArm2) + 1) ||
           id == float(motion::index(motion::Part::RightArm2) + 1);
    return n;
  };
  const int sharp = wing_pixels(0), blurred = wing_pixels(1.0);
  EXPECT_GT(sharp, 20);
  EXPECT_GT(blurred, 1.3 * sharp) << "sharp " << sharp << " blurred " << blurred;
  std::printf("wing pixels: sharp %d, blurred %d\n", sharp, blurred);
}

TEST(Render, BatchedPrimaryRaysMatchTheScalarOnesToTheBit) {
  render::ShutterCameras cams;
  cams.open = render::Camera::look_at({1, 2, 3}, {0, 1.5, -4}, {0, 1, 0}, 0.6, 16.0 / 9.0);
  cams.close = render::Camera::look_at({1.3, 2.1, 2.6}, {0.2, 1.4, -4}, {0, 1, 0}, 0.6, 16.0 / 9.0);
  render::IntegratorSettings st;
  st.width = 97;
  st.height = 45;
  // The box and a filter that reaches into the neighbours (its table, inlined into both).
  for (auto filter : {scene::RenderDesc::Filter::Box, scene::RenderDesc::Filter::Gaussian})
    for (bool moving : {true, false})
      for (bool blur : {true, false}) {
        st.filter = filter;
        cams.moving = moving;
        st.motion_blur = blur;
        for (int y = 0; y < st.height; y += 11)
          for (int x = 0; x < st.width; x += 16) {  // a tile row's run
            const int count = std::min(16, st.width - x);
            std::vector<render::PixelSampler> samplers;
            for (int i = 0; i < count; ++i)
              samplers.emplace_back(7u, 3u, std::uint32_t(x + i), std::uint32_t(y));
            for (std::uint32_t s = 0; s < 5; ++s) {
              render::Ray batch[16];
              render::primary_rays(cams, st, samplers.data(), x, y, s, count, batch);
              // The integrator's form: only the arrays (room for 16), no Ray structs.
              float f[7][16];
              const render::PrimaryArrays arrays{f[0], f[1], f[2], f[3], f[4], f[5], f[6]};
              render::RayBlock block;
              render::primary_rays(cams, st, samplers.data(), x, y, s, count, nullptr, nullptr,
                                   &block, &arrays);
              for (int i = 0; i < count; ++i) {
                const render::Ray one = render::primary_ray(cams, st, samplers[i], x + i, y, s);
                ASSERT_EQ(std::memcmp(&one, &batch[i], sizeof(render::Ray)), 0)
                    << x + i << ", " << y << ", " << s;
                const float want[7] = {one.org.x, one.org.y, one.org.z, one.dir.x,
                                       one.dir.y, one.dir.z, one.time};
                for (int c = 0; c < 7; ++c) ASSERT_EQ(want[c], f[c][i]) << c << " " << x + i;
                ASSERT_EQ(one.dir.y, block.dir_y[i]);
              }
            }
          }
      }
}

// A 0.7 m checker seen from a camera 3 m up, at 320×180: the ground tests' view.
struct CheckerView {
  render::Environment env = [] {
    scene::SceneDesc sc = side_view();
    sc.ground.kind = scene::GroundDesc::Kind::Checker;
    sc.ground.checker_size = 0.7;
    return render::Environment::from(sc);
  }();
  render::Camera cam =
      render::Camera::look_at({0.3, 3, 0.2}, {0, 1, -20}, {0, 1, 0}, 0.8, 16.0 / 9.0);
  render::PixelFootprint fp = render::pixel_footprint(cam, 320, 180);
};

// The checker filtered four lanes at once gives each lane what it gives
// that lane alone: rays from a camera 3 m up to points from under the
// camera to past the horizon, so footprints inside one square, across
// several, and reaching the horizon (a lane's data must not leak into
// another's).
TEST(Render, BatchedGroundAlbedoMatchesOneLaneAtATime) {
  const CheckerView view;
  const render::Environment& env = view.env;
  const render::Camera& cam = view.cam;
  const render::PixelFootprint& fp = view.fp;
  std::vector<render::Ray> rays;
  std::vector<glm::vec3> points;
  for (int i = 0; i < 61; ++i) {
    const float a = 0.05f * float(i) - 1.5f, b = -0.02f - 0.013f * float(i % 17);
    render::Ray r;
    r.org = glm::vec3(cam.position);
    r.dir = glm::normalize(glm::vec3(std::sin(a), b, -std::cos(a)));
    rays.push_back(r);
    points.push_back(r.org + r.dir * ((env.ground_height - r.org.y) / r.dir.y));
  }
  int mixed = 0;
  for (int n = 1; n <= 4; ++n)
    for (size_t first = 0; first + n <= rays.size(); first += n) {
      const render::Ray* rp[4];
      const glm::vec3* pp[4];
      glm::vec3 got[4], *out[4];
      for (int i = 0; i < n; ++i)
        rp[i] = &rays[first + i], pp[i] = &points[first + i], out[i] = &got[i];
      render::filtered_ground_albedo4(env, fp, rp, pp, n, out);
      for (int i = 0; i < n; ++i) {
        const glm::vec3 one =
            render::filtered_ground_albedo(env, fp, rays[first + i], points[first + i]);
        ASSERT_EQ(std::memcmp(&one, &got[i], sizeof one), 0) << first + i << " of " << n;
        mixed += one != env.ground_color && one != env.ground_color2;
      }
    }
  EXPECT_GT(mixed, 20);  // footprints across squares, not only single squares
}

// The checker filtered from the lit samples' arrays (the integrator's
// path) gives each ground lane what filtered_ground_albedo gives it alone,
// and leaves the other lanes as they were.
TEST(Render, GroundAlbedoFromArraysMatchesOneLaneAtATime) {
  const CheckerView view;
  const render::Environment& env = view.env;
  const render::Camera& cam = view.cam;
  const render::PixelFootprint& fp = view.fp;
  constexpr size_t kCount = 64;
  std::vector<float> ox(kCount), oy(kCount), oz(kCount), wx(kCount), wy(kCount), wz(kCount),
      x(kCount), z(kCount), r(kCount, -1), g(kCount, -1), b(kCount, -1);
  std::vector<unsigned char> ground(kCount);
  std::vector<glm::vec3> want(kCount);
  int mixed = 0;
  for (size_t i = 0; i < kCount; ++i) {
    const float a = 0.05f * float(i) - 1.5f, d = -0.02f - 0.013f * float(i % 17);
    render::Ray ray;
    ray.org = glm::vec3(cam.position) + glm::vec3(0.01f * float(i), 0, 0);
    ray.dir = glm::normalize(glm::vec3(std::sin(a), d, -std::cos(a)));
    const glm::vec3 p = ray.org + ray.dir * ((env.ground_height - ray.org.y) / ray.dir.y);
    ox[i] = ray.org.x, oy[i] = ray.org.y, oz[i] = ray.org.z;
    wx[i] = -ray.dir.x, wy[i] = -ray.dir.y, wz[i] = -ray.dir.z, x[i] = p.x, z[i] = p.z;
    ground[i] = i % 5 != 3;  // some lanes are a bird's: not written
    want[i] = render::filtered_ground_albedo(env, fp, ray, p);
    mixed += ground[i] && want[i] != env.ground_color && want[i] != env.ground_color2;
  }
  render::GroundLanes lanes{kCount,    ox.data(), oy.data(), oz.data(), wx.data(),
                            wy.data(), wz.data(), x.data(),  z.data(),  ground.data(),
                            r.data(),  g.data(),  b.data()};
  render::filtered_ground_albedos(env, fp, lanes);
  for (size_t i = 0; i < kCount; ++i) {
    const glm::vec3 got(r[i], g[i], b[i]);
    if (!ground[i]) {
      ASSERT_EQ(got, glm::vec3(-1)) << i;
      continue;
    }
    ASSERT_EQ(std::memcmp(&want[i], &got, sizeof got), 0) << i;
  }
  EXPECT_GT(mixed, 10);  // footprints across squares, not only single squares
}

TEST(Render, BatchedShadowRaysMatchTheScalarOnes) {
  scene::SceneDesc sc = side_view();
  sc.sun.angular_diameter_rad = 0.05;
  const render::Environment env = render::Environment::from(sc);
  std::vector<render::Lane> lanes(64);
  std::vector<render::PixelSampler> samplers;
  for (size_t i = 0; i < lanes.size(); ++i) {
    samplers.emplace_back(1u, 2u, std::uint32_t(i), 7u);
    const float a = 0.37f * float(i), b = 0.11f * float(i) - 3.0f;
    lanes[i].hit = true;
    lanes[i].position = {40.0f * std::sin(a), 0.5f * float(i), -3.0f * b};
    lanes[i].surface.normal = i % 3 == 0
                                  ? glm::vec3(0, 1, 0)
                                  : glm::normalize(glm::vec3(std::cos(a) * std::cos(b), std::sin(b),
                                                             std::sin(a) * std::cos(b)));
  }
  lanes[5].surface.normal = {0, 0, -1};
  lanes[7].surface.normal = {0, -0.0f, 1};
  for (int n = 1; n <= 4; ++n)
    for (size_t first = 0; first + n <= lanes.size(); first += n)
      for (std::uint32_t s = 0; s < 3; ++s) {
        const render::Lane* lp[4];
        const render::PixelSampler* sp[4];
        std::uint32_t ss[4];
        float times[4];
        for (int i = 0; i < n; ++i)
          lp[i] = &lanes[first + i], sp[i] = &samplers[first + i], ss[i] = s + i,
          times[i] = 0.1f * float(i);
        render::Ray sun[4], sky[4];
        render::shadow_rays4(env, lp, sp, ss, times, n, sun, sky);
        for (int i = 0; i < n; ++i) {
          render::Ray one_sun, one_sky;
          render::shadow_rays(env, lanes[first + i], samplers[first + i], ss[i], times[i], one_sun,
                              one_sky);
          // Origins, times and extents to the bit; directions within a few
          // float ulps, the lanes' sin and cos (render/vector_libm.h) being
          // polynomials where scalar libm is within 1 ulp.
          for (const auto& [one, four] : {std::pair(one_sun, sun[i]), std::pair(one_sky, sky[i])}) {
            ASSERT_EQ(std::memcmp(&one.org, &four.org, sizeof one.org), 0) << first + i;
            ASSERT_EQ(one.time, four.time);
            ASSERT_EQ(one.tnear, four.tnear);
            ASSERT_EQ(one.tfar, four.tfar);
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(one.dir[c], four.dir[c], 1e-6f) << first + i;
          }
        }
      }
}

// The row's lit samples set up eight lanes at a time from their arrays
// (the integrator's path) give the same bits as the four-lane set-up from
// Lane structs (the bench's path): origins, directions, times, extents.
TEST(Render, LitSampleShadowRaysMatchTheFourLaneOnesToTheBit) {
  scene::SceneDesc sc = side_view();
  sc.sun.angular_diameter_rad = 0.05;
  const render::Environment env = render::Environment::from(sc);
  constexpr size_t kCount = 45;  // not a multiple of 8 or 16: padded lanes too
  render::LitSamples lit;
  lit.resize(kCount);
  std::vector<render::Lane> lanes(kCount);
  std::vector<render::PixelSampler> samplers;
  for (size_t i = 0; i < kCount; ++i) {
    samplers.emplace_back(3u, 4u, std::uint32_t(i), 9u);
    const float a = 0.41f * float(i), b = 0.07f * float(i) - 1.0f;
    render::Lane& l = lanes[i];
    l.position = {30.0f * std::sin(a), 0.3f * float(i), -2.0f * b};
    l.surface.normal = i % 4 == 0 ? glm::vec3(0, 1, 0)
                                  : glm::normalize(glm::vec3(std::cos(a), std::sin(b), -0.4f));
    const std::uint32_t s = std::uint32_t(i % 5);
    const glm::vec2 u1 = samplers[i].get2(s, render::dim2::kSun),
                    u2 = samplers[i].get2(s, render::dim2::kSky);
    lit.px[i] = l.position.x, lit.py[i] = l.position.y, lit.pz[i] = l.position.z;
    lit.nx[i] = l.surface.normal.x, lit.ny[i] = l.surface.normal.y;
    lit.nz[i] = l.surface.normal.z;
    lit.u1x[i] = u1.x, lit.u1y[i] = u1.y, lit.u2x[i] = u2.x, lit.u2y[i] = u2.y;
    lit.time[i] = 0.02f * float(i);
  }
  lit.count = kCount;
  lit.pad();
  std::vector<render::RayBlock> sun((kCount + 15) / 16), sky(sun.size());
  render::shadow_rays(env, lit, sun.data(), sky.data());
  for (size_t i = 0; i < kCount; ++i) {
    const render::Lane* lp[1] = {&lanes[i]};
    const render::PixelSampler* sp[1] = {&samplers[i]};
    const std::uint32_t s = std::uint32_t(i % 5);
    render::Ray one_sun, one_sky;
    render::shadow_rays4(env, lp, sp, &s, &lit.time[i], 1, &one_sun, &one_sky);
    for (const auto& [one, block] :
         {std::pair(one_sun, &sun[i / 16]), std::pair(one_sky, &sky[i / 16])}) {
      const size_t l = i % 16;
      const float got[9] = {block->org_x[l], block->org_y[l], block->org_z[l],
                            block->dir_x[l], block->dir_y[l], block->dir_z[l],
                            block->tnear[l], block->tfar[l],  block->time[l]};
      const float want[9] = {one.org.x, one.org.y, one.org.z, one.dir.x, one.dir.y,
                             one.dir.z, one.tnear, one.tfar,  one.time};
      ASSERT_EQ(std::memcmp(got, want, sizeof got), 0) << i;
    }
  }
}

// The shadow rays' sin and cos of a turn and the shading's pow, four lanes
// at a time (the eight-lane kernels run the same operations), against libm
// in double over the ranges the renderer uses them on.
TEST(Render, LaneSinCosAndPowAreWithinAFewFloatUlps) {
  using F4 = float __attribute__((vector_size(16)));
  double worst_trig = 0, worst_pow = 0;
  for (int i = 0; i <= 100000; i += 4) {
    F4 u, s, c;
    for (int l = 0; l < 4; ++l) u[l] = std::min(1.0f, float(i + l) / 100000.0f);
    render::vmath::sincos_turn(u, s, c);
    for (int l = 0; l < 4; ++l) {
      const double a = 2 * std::numbers::pi * double(u[l]);
      worst_trig =
          std::max({worst_trig, std::abs(s[l] - std::sin(a)), std::abs(c[l] - std::cos(a))});
    }
  }
  EXPECT_LT(worst_trig, 3e-7);  // two and a half ulps of 1
  for (float y : {0.0f, 0.125f, 1.0f, 1.125f, 8.0f, 100.0f, 1998.0f})
    for (int i = 0; i <= 4000; i += 4) {
      F4 x;
      for (int l = 0; l < 4; ++l)  // in [0, 1], dense near 0
        x[l] = std::pow(float(std::min(i + l, 4000)) / 4000.0f, 3.0f);
      const F4 p = render::vmath::pow_nonneg(x, F4{} + y);
      for (int l = 0; l < 4; ++l) {
        const double want = std::pow(double(x[l]), double(y));
        if (y == 0 || x[l] == 0) {
          ASSERT_EQ(p[l], y == 0 ? 1.0f : 0.0f) << x[l] << "^" << y;
        } else if (want > 1e-30) {
          worst_pow = std::max(worst_pow, std::abs(p[l] - want) / want);
        } else {
          ASSERT_LT(p[l], 1e-29f) << x[l] << "^" << y;
        }
      }
    }
  EXPECT_LT(worst_pow, 1e-5);  // a 1998 exponent multiplies log2's error by 1998
  std::printf("sin/cos within %.2g, pow within %.2g relative\n", worst_trig, worst_pow);
}

TEST(Render, SamplerPairsMatchTheirScalarFormula) {
  auto fract = [](double x) {
    const float f = static_cast<float>(x - static_cast<double>(static_cast<std::int64_t>(x)));
    return f < 1.0f ? f : 0.0f;
  };
  constexpr double a1 = 0.7548776662466927, a2 = 0.5698402909980532;
  for (std::uint32_t px = 0; px < 64; ++px) {
    const render::PixelSampler sp(3u, 9u, px, 5u);
    for (std::uint32_t pair = 0; pair < 5; ++pair) {
      // The offsets as get2 draws them: sample −1 + 1 = 0 steps.
      const glm::vec2 o = sp.get2(0xffffffffu, pair);
      for (std::uint32_t s :
           {0u, 1u, 2u, 15u, 16u, 255u, 65535u, 1000000u, (1u << 30) - 1, 1u << 30, 4000000000u}) {
        const glm::vec2 g = sp.get2(s, pair);
        const glm::vec2 want(fract(double(o.x) + a1 * (s + 1)), fract(double(o.y) + a2 * (s + 1)));
        ASSERT_EQ(std::memcmp(&g, &want, sizeof g), 0) << px << " " << pair << " " << s;
      }
    }
  }
}

// Both (bird, part) numberings are one-to-one and come back through their
// inverses; the ID channel keeps 0 for "no bird" and the 8-slot layout that
// reference EXRs and user tools read (bird 1's body is 9).
TEST(Render, BirdPartNumberingsRoundTrip) {
  std::vector<char> seen_id(size_t(render::frame_id(1000, 0)), 0);
  for (int bird = 0; bird < 1000; ++bird)
    for (int part = 0; part < motion::kPartCount; ++part) {
      const int id = render::frame_id(bird, part);
      ASSERT_GT(id, 0);
      EXPECT_EQ(seen_id[size_t(id)]++, 0) << bird << " " << part;
      const render::BirdPart a = render::bird_part_of_frame_id(id);
      EXPECT_EQ(a.bird, bird);
      EXPECT_EQ(a.part, part);
      const unsigned prim = render::part_primitive(bird, part);
      EXPECT_EQ(prim, unsigned(bird * motion::kPartCount + part));  // dense: instance index
      const render::BirdPart b = render::bird_part_of_primitive(prim);
      EXPECT_EQ(b.bird, bird);
      EXPECT_EQ(b.part, part);
    }
  EXPECT_EQ(render::frame_id(1, 0), 9);
  EXPECT_EQ(render::frame_id(0, motion::kPartCount - 1), 7);
}
