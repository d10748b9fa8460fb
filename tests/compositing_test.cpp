// The compositing passes (issue 17, docs/compositing.md): Cryptomatte IDs as
// the spec hashes them, mattes from the real samples, motion vectors that
// carry a turning bird onto the next frame, and the header's worldToNDC
// that puts the record's wingtips on the hand wings.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "app/preflight.h"
#include "frames/frame_writer.h"
#include "geometry/bird_mesh.h"
#include "render/compositing_passes.h"
#include "render/cryptomatte.h"
#include "render/part_ids.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "test_support.h"

namespace wingbeat {
namespace {

namespace fs = std::filesystem;

scene::SceneDesc turn_scene(int threads = 0, double shutter = 0.5) {
  scene::SceneDesc sc = scene::load_scene(testing::source_path("tests/compositing/turn.toml"));
  sc.render.threads = threads;
  sc.render.shutter = shutter;
  return sc;
}

image::FrameImage render(render::Renderer& r, int frame) {
  render::FrameTiming t;
  return r.render_frame(frame, t);
}

const image::CryptomatteLayer& layer(const image::FrameImage& img, const std::string& name) {
  for (const image::CryptomatteLayer& c : img.cryptomatte)
    if (c.name == name) return c;
  throw std::runtime_error("no layer " + name);
}

// A name's coverage in each pixel, as a Cryptomatte decoder sums it.
std::vector<float> matte(const image::CryptomatteLayer& c, const std::vector<std::string>& names) {
  std::vector<float> ids;
  for (const std::string& n : names)
    ids.push_back(render::cryptomatte_float(render::cryptomatte_hash(n)));
  const size_t per = 2 * static_cast<size_t>(c.ranks), n = c.values.size() / per;
  std::vector<float> m(n, 0.0f);
  for (size_t i = 0; i < n; ++i)
    for (size_t r = 0; r < per; r += 2)
      if (std::find(ids.begin(), ids.end(), c.values[i * per + r]) != ids.end())
        m[i] += c.values[i * per + r + 1];
  return m;
}

double soft_iou(const std::vector<float>& a, const std::vector<float>& b) {
  double inter = 0, uni = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    inter += std::min(a[i], b[i]);
    uni += std::max(a[i], b[i]);
  }
  return uni > 0 ? inter / uni : 0;
}

TEST(Cryptomatte, HashesAndFloatsAreTheSpecsExamples) {
  // Cryptomatte specification 1.2.0, "Example code and conversions".
  EXPECT_EQ(render::cryptomatte_hash("torus"), 4053562365u);
  EXPECT_FLOAT_EQ(render::cryptomatte_float(4053562365u), -1.54943624832e+30f);
  EXPECT_EQ(render::cryptomatte_hash("\xd1\x80\xd0\xb0\xd0\xb2\xd0\xbd\xd0\xb8\xd0\xbd\xd0\xb0"),
            2518896926u);  // равнина in UTF-8
  EXPECT_FLOAT_EQ(render::cryptomatte_float(2518896926u), -1.31926312124e-25f);
  // The exponent is kept off 0 and 255 (no zero, subnormal, inf or NaN IDs).
  EXPECT_TRUE(std::isnormal(render::cryptomatte_float(0u)));
  EXPECT_TRUE(std::isfinite(render::cryptomatte_float(0x7f800000u)));
  EXPECT_EQ(render::cryptomatte_hex(render::cryptomatte_float(4053562365u)), "f19c73fd");
}

TEST(Cryptomatte, BirdMatteIsItsCoverageSoftWhereBlurred) {
  render::Renderer r(turn_scene());
  const image::FrameImage img = render(r, 12);
  const std::vector<float> bird = matte(layer(img, "CryptoObject"), {"gull_a"});
  std::vector<float> alpha(img.pixel_count());
  int soft = 0, covered = 0;
  for (size_t i = 0; i < alpha.size(); ++i) {
    alpha[i] = img.rgba[4 * i + 3];
    soft += bird[i] > 0.05f && bird[i] < 0.95f;
    covered += bird[i] > 0.5f;
  }
  // The matte is the bird's share of the pixel's samples, as alpha is.
  EXPECT_GT(soft_iou(bird, alpha), 0.999);
  EXPECT_GT(covered, 200);
  // Blurred wing edges: many pixels part covered.
  EXPECT_GT(soft, covered / 4) << "covered " << covered;
  // Every pixel's ranked coverages (with the no-bird ID 0) sum to 1.
  const image::CryptomatteLayer& c = layer(img, "CryptoObject");
  for (size_t i = 0; i < img.pixel_count(); i += 97) {
    float sum = 0;
    for (int k = 0; k < c.ranks; ++k) sum += c.values[i * 2 * c.ranks + 2 * k + 1];
    EXPECT_NEAR(sum, 1.0f, 1e-5f) << i;
  }
}

TEST(Cryptomatte, PartMatteAgreesWithTheIdPassWhereItIsSure) {
  render::Renderer r(turn_scene(0, 0.0));  // sharp: the ID pass's nearest sample is the part
  const image::FrameImage img = render(r, 12);
  const std::vector<float> hands = matte(layer(img, "CryptoMaterial"), {"LeftArm2", "RightArm2"});
  // Where nearly all samples saw a hand wing, the ID pass's nearest sample is
  // one; where nearly none did, it is not (edges, part covered, may go either way).
  int sure = 0, agree = 0, hand_pixels = 0;
  for (size_t i = 0; i < img.pixel_count(); ++i) {
    const int id = static_cast<int>(img.id[i]);
    const bool hand = id == render::frame_id(0, 4) || id == render::frame_id(0, 6);
    hand_pixels += hand;
    if (hands[i] > 0.1f && hands[i] < 0.9f) continue;
    ++sure;
    agree += hand == (hands[i] >= 0.9f);
  }
  ASSERT_GT(hand_pixels, 20);
  EXPECT_GE(double(agree) / sure, 0.999) << agree << " of " << sure;
  // All parts' mattes add up to the bird's.
  std::vector<std::string> parts;
  for (motion::Part p : motion::kParts) parts.emplace_back(motion::part_name(p));
  const std::vector<float> all = matte(layer(img, "CryptoMaterial"), parts),
                           bird = matte(layer(img, "CryptoObject"), {"gull_a"});
  EXPECT_GT(soft_iou(all, bird), 0.999);
}

TEST(Cryptomatte, SameBytesWithOneAndTwoThreads) {
  render::Renderer one(turn_scene(1)), two(turn_scene(2));
  const image::FrameImage a = render(one, 12), b = render(two, 12);
  ASSERT_EQ(a.cryptomatte.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    ASSERT_EQ(a.cryptomatte[k].values.size(), b.cryptomatte[k].values.size());
    EXPECT_EQ(0, std::memcmp(a.cryptomatte[k].values.data(), b.cryptomatte[k].values.data(),
                             a.cryptomatte[k].values.size() * sizeof(float)));
  }
  ASSERT_EQ(a.motion.size(), b.motion.size());
  EXPECT_EQ(0, std::memcmp(a.motion.data(), b.motion.data(), a.motion.size() * sizeof(float)));
}

std::vector<bool> mask_of(const image::FrameImage& img) {
  std::vector<bool> m(img.pixel_count());
  for (size_t i = 0; i < m.size(); ++i) m[i] = img.rgba[4 * i + 3] > 0.5f;
  return m;
}

double iou(const std::vector<bool>& a, const std::vector<bool>& b) {
  int inter = 0, uni = 0;
  for (size_t i = 0; i < a.size(); ++i) inter += a[i] && b[i], uni += a[i] || b[i];
  return uni > 0 ? double(inter) / uni : 0;
}

TEST(MotionVectors, CarryFrameNOntoFrameNPlusOne) {
  // Sharp, so each mask is the bird's outline at its frame's time, and at
  // 320x180, so the wings are more than a pixel or two thick.
  scene::SceneDesc sc = turn_scene(0, 0.0);
  sc.render.width = 320, sc.render.height = 180;
  render::Renderer r(sc);
  const image::FrameImage now = render(r, 12), next = render(r, 13);
  const int w = now.width, h = now.height;
  const std::vector<bool> mask_now = mask_of(now), mask_next = mask_of(next);
  // Each bird pixel of frame N moved by its forward vector (u right, v up):
  // its area as four points a quarter pixel from its centre, so a wing that
  // turns towards the camera, and so grows, leaves fewer holes.
  std::vector<bool> moved(mask_now.size(), false);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (!mask_now[i]) continue;
      for (const double dx : {-0.25, 0.25})
        for (const double dy : {-0.25, 0.25}) {
          const int tx = static_cast<int>(std::lround(x + dx + now.motion[4 * i])),
                    ty = static_cast<int>(std::lround(y + dy - now.motion[4 * i + 1]));
          if (tx >= 0 && ty >= 0 && tx < w && ty < h)
            moved[static_cast<size_t>(ty) * w + tx] = true;
        }
    }
  // Close the one-pixel holes a forward splat leaves where the bird grows.
  std::vector<bool> closed = moved;
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 1; x + 1 < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      const int n = moved[i - 1] + moved[i + 1] + moved[i - w] + moved[i + w];
      if (n >= 3) closed[i] = true;
    }
  const double still = iou(mask_now, mask_next), carried = iou(closed, mask_next);
  // The bird moves far enough that standing still would not do.
  EXPECT_LT(still, 0.6);
  EXPECT_GE(carried, 0.9) << "without the vectors " << still;
  std::printf(
      "IoU of frame N+1's bird mask with frame N's moved by the vectors %.4f, unmoved %.4f\n",
      carried, still);
  // And the backward vectors of frame N+1 lead back to frame N's bird.
  int back_hits = 0, back_total = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (!mask_next[i]) continue;
      const int tx = static_cast<int>(std::lround(double(x) + next.motion[4 * i + 2])),
                ty = static_cast<int>(std::lround(double(y) - next.motion[4 * i + 3]));
      ++back_total;
      back_hits +=
          tx >= 0 && ty >= 0 && tx < w && ty < h && mask_now[static_cast<size_t>(ty) * w + tx];
    }
  EXPECT_GE(double(back_hits) / back_total, 0.9);
}

// The hand wing's outermost vertex (largest |x| in the part's frame: the
// wings reach along ±X), for the message only.
glm::dvec3 mesh_tip(const geometry::Mesh& hand) {
  glm::dvec3 tip(0);
  for (const glm::vec3& v : hand.positions)
    if (std::abs(v.x) > std::abs(tip.x)) tip = glm::dvec3(v);
  return tip;
}

// The record's wingtips (motion::Pose::tip_left/right, `wingbeat motion`'s
// tip_l_*, tip_r_* columns), projected with the worldToNDC the EXR header
// holds, land on the hand wing the ID pass shows. Before the hand's tip was
// put on the rig's (geometry/wing_planform.h) they missed it by 2-3 px.
TEST(CameraHeader, WorldToNdcPutsTheRecordsWingtipsOnTheHandWings) {
  const fs::path dir = testing::test_case_dir("compositing");
  scene::SceneDesc sc = turn_scene(0, 0.0);  // sharp: the tips are where the pose says
  render::Renderer r(sc);
  const geometry::BirdModel model = geometry::build_bird(r.flights()[0].desc.species);
  int checked = 0;
  double worst = 0;
  for (int frame : {10, 11, 12, 14, 16, 18}) {
    const image::FrameImage img = render(r, frame);
    image::FrameMetadata meta;
    meta.camera = render::camera_header(r.camera_for_frame(frame));
    const std::string path = (dir / ("f" + std::to_string(frame) + ".exr")).string();
    image::write_frame(path, img, meta);
    // Read the matrix back from the file, as a compositor would.
    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in);
    const OIIO::ParamValue* p = in->spec().find_attribute("worldToNDC", OIIO::TypeMatrix44);
    ASSERT_TRUE(p);
    std::array<float, 16> m;
    std::memcpy(m.data(), p->data(), sizeof m);
    const motion::Pose pose = motion::pose(r.flights()[0], sc.clip.time_of_frame(frame));
    for (const int part : {4, 6}) {  // LeftArm2, RightArm2
      const glm::dvec3 tip = part == 4 ? pose.tip_left : pose.tip_right;
      const glm::dvec3 mesh = pose.part_to_world[part].apply(mesh_tip(model.parts[part]));
      // Imath's multVecMatrix: row vector times M, then the homogeneous divide.
      double v[4];
      for (int j = 0; j < 4; ++j)
        v[j] = tip.x * m[j] + tip.y * m[4 + j] + tip.z * m[8 + j] + m[12 + j];
      const double px = v[0] / v[3] * img.width, py = v[1] / v[3] * img.height;
      // The nearest pixel the ID pass gives this hand wing.
      double best = 1e9;
      for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
          const int id = static_cast<int>(img.id[static_cast<size_t>(y) * img.width + x]);
          if (id != render::frame_id(0, part)) continue;
          // Distance to the pixel's square, not its centre.
          const double dx = std::max(0.0, std::abs(x + 0.5 - px) - 0.5),
                       dy = std::max(0.0, std::abs(y + 0.5 - py) - 0.5);
          best = std::min(best, std::hypot(dx, dy));
        }
      EXPECT_LE(best, 1.0) << "frame " << frame << " part " << part << " record's tip at " << px
                           << ", " << py << "; the mesh's outermost vertex is "
                           << glm::length(mesh - tip) << " m from it";
      worst = std::max(worst, best);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12);
  std::printf("record's wingtips: farthest %.3f px from a hand-wing pixel of the ID pass\n", worst);
}

// Peak resident memory of one `wingbeat ARGS...` run, in MiB (wait4's rusage
// of that child alone); -1 when it did not exit 0.
double peak_mib_of_run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::string binary = WINGBEAT_BINARY;
  argv.push_back(binary.data());
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  struct rusage ru {};
  if (pid < 0 || wait4(pid, &status, 0, &ru) != pid) return -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return double(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB
}

// Issue 17: a PNG holds no Cryptomatte or vectors, so a render to PNG must
// not build their films. At 640x360 with 16 ranks they are ~130 MB (16 B a
// rank while rendering, 16 B a rank in the frame, 44 B of vectors a pixel).
TEST(Preflight, APngFrameBuildsNoPassesItCannotHold) {
  const fs::path dir = testing::test_case_dir("compositing");
  const fs::path scene = dir / "turn.toml";
  std::string turn = testing::read_text(testing::source_path("tests/compositing/turn.toml"));
  testing::write_text(scene, turn);  // passes: all six
  testing::write_text(dir / "plain.toml", turn.replace(turn.find("passes ="), 6, "# passes"));
  const auto run = [&](const fs::path& file, const std::string& out) {
    return peak_mib_of_run({"render", file.string(), "--frames", "12", "--resolution", "640x360",
                            "--spp", "1", "--threads", "1", "--cryptomatte-levels", "16", "--quiet",
                            "--out", (dir / out).string()});
  };
  const double plain = run(dir / "plain.toml", "plain.####.png");
  const double png = run(scene, "passes.####.png");
  const double exr = run(scene, "passes.####.exr");
  std::printf("peak RSS: PNG without passes %.1f MiB, PNG with all six %.1f MiB, EXR %.1f MiB\n",
              plain, png, exr);
  ASSERT_GT(plain, 0);
  ASSERT_GT(png, 0);
  ASSERT_GT(exr, 0);
  EXPECT_LT(png - plain, 16.0);  // the films are ~124 MiB: none of them
  EXPECT_GT(exr - plain, 90.0);  // and the measurement sees them where they are made
  // The preflight says the same.
  app::MemoryRequest r{640, 360, 1, "png", 0, 0, 0, 1, 16, true};
  const app::MemoryEstimate with = app::estimate_memory(r);
  r.cryptomatte_levels = 0;
  r.vector = false;
  EXPECT_EQ(with.total(), app::estimate_memory(r).total());
}

TEST(Preflight, CompositingPassesCountInTheMemoryEstimate) {
  app::MemoryRequest r{1920, 1080, 1, "exr", 0, 0, 0};
  const app::MemoryEstimate plain = app::estimate_memory(r);
  r.cryptomatte_levels = 6;
  const app::MemoryEstimate crypto = app::estimate_memory(r);
  r.vector = true;
  const app::MemoryEstimate both = app::estimate_memory(r);
  const std::uint64_t px = 1920ull * 1080ull;
  // Two types × 6 ranks × (8 B ranked + 8 B in the frame), 24 float channels to encode.
  EXPECT_EQ(crypto.film - plain.film, px * 6 * 32);
  EXPECT_EQ(crypto.encode - plain.encode, px * 24 * 8);
  EXPECT_EQ(both.film - crypto.film, px * 44);
  // A PNG holds no passes: no encoding for them.
  r.format = "png";
  EXPECT_EQ(app::estimate_memory(r).encode,
            app::estimate_memory({1920, 1080, 1, "png", 0, 0, 0}).encode);
  // So a tight machine refuses the passes where it takes the plain frame.
  EXPECT_GT(both.total(), plain.total() + (400ull << 20));
}

}  // namespace
}  // namespace wingbeat
