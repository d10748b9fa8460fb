// The defaults a new user meets first (issue 19): the README's smallest scene
// and a follow camera without an offset show every species at a useful size,
// and an orbit without a centre circles a bird flapping in place.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "render/renderer.h"
#include "scene/scene.h"

using namespace wingbeat;

namespace {

// Where the bird is on the film: its ID-mask bounding box and pixel count.
struct Mask {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  long pixels = 0;
  int width() const { return x1 >= x0 ? x1 - x0 + 1 : 0; }
  double centre_x() const { return 0.5 * (x0 + x1); }
  double centre_y() const { return 0.5 * (y0 + y1); }
};

Mask bird_mask(const image::FrameImage& img) {
  Mask m;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.id[size_t(y) * img.width + x] > 0) {
        m.x0 = std::min(m.x0, x), m.x1 = std::max(m.x1, x);
        m.y0 = std::min(m.y0, y), m.y1 = std::max(m.y1, y);
        ++m.pixels;
      }
  return m;
}

Mask render_mask(const scene::SceneDesc& sc, int frame) {
  render::Renderer r(sc);
  render::FrameTiming t;
  return bird_mask(r.render_frame(frame, t));
}

// The README's smallest useful scene, with another species, flapping
// throughout: what is measured is how the camera frames the span, and a
// bounding sparrow (its `auto` style) is folded at the middle frame.
std::string readme_scene(const std::string& species) {
  return "[[bird]]\nspecies = \"" + species +
         "\"\nmodel = \"natural\"\nflight_style = \"flap\"\n"
         "route = [[0, 2, 0], [10, 10, 0], [20, 10, 0], [30, 2, 0]]\n";
}

const char* kSpecies[] = {"sparrow", "pigeon", "gull", "albatross", "buzzard"};

}  // namespace

// At the default 960x540, in the middle of the clip, with no [camera] and no
// options: the bird spans at least 96 px (a tenth of the frame) and covers at
// least 0.6 % of it, whatever its size (the old fixed view of the whole route
// showed a gull 34 px wide and a sparrow 6 px). One sample per pixel: the ID
// mask does not need more.
TEST(Defaults, TheReadmeSceneShowsEverySpeciesAtAUsefulSize) {
  for (const char* species : kSpecies) {
    scene::SceneDesc sc = scene::parse_scene(readme_scene(species), "smallest.toml");
    ASSERT_EQ(sc.render.width, 960);
    ASSERT_EQ(sc.render.height, 540);
    sc.render.spp = 1;
    const Mask m = render_mask(sc, (sc.clip.frame_count + 1) / 2);
    EXPECT_GE(m.width(), 96) << species;
    EXPECT_GE(double(m.pixels) / (960.0 * 540.0), 0.006) << species;
    // ... and it is whole: not cut by the frame's edges.
    EXPECT_GT(m.x0, 0) << species;
    EXPECT_LT(m.x1, 959) << species;
    EXPECT_GT(m.y0, 0) << species;
    EXPECT_LT(m.y1, 539) << species;
  }
}

// mode = "follow" without an offset: the same span-scaled view (the old
// default sat 5 m straight behind: a sparrow was a few pixels seen tail-on).
TEST(Defaults, AFollowCameraWithoutOffsetScalesWithTheBird) {
  for (const char* species : kSpecies) {
    scene::SceneDesc sc = scene::parse_scene(
        readme_scene(species) + "[camera]\nmode = \"follow\"\n[render]\nspp = 1\n", "f.toml");
    const Mask m = render_mask(sc, (sc.clip.frame_count + 1) / 2);
    EXPECT_GE(m.width(), 96) << species;
    EXPECT_GE(double(m.pixels) / (960.0 * 540.0), 0.006) << species;
  }
}

// Issue 19's turntable: a custom bird in place at 1.5 m, orbit radius 3.5 m,
// no centre. The orbit circles the bird (not the origin at ground level,
// which showed only the shadow): in every eighth of the turn the bird is in
// the middle third of the frame and covers at least 0.2 % of it (seen edge-on, 0.36 %).
TEST(Defaults, AnOrbitWithoutCentreCirclesABirdInPlace) {
  const scene::SceneDesc sc = scene::parse_scene(
      "[clip]\nframes = 48\n"
      "[[bird]]\nspecies = \"gull\"\nmass = 1.2\nspan = 1.5\naspect_ratio = 9\n"
      "position = [0, 1.5, 0]\nmode = \"level\"\n"
      "[camera]\nmode = \"orbit\"\nradius = 3.5\n"
      "[render]\nresolution = [192, 108]\nspp = 1\n",
      "turntable.toml");
  render::Renderer r(sc);
  for (int frame = 1; frame <= 48; frame += 6) {
    render::FrameTiming t;
    const Mask m = bird_mask(r.render_frame(frame, t));
    EXPECT_GE(double(m.pixels) / (192.0 * 108.0), 0.002) << "frame " << frame;
    EXPECT_NEAR(m.centre_x(), 96, 32) << "frame " << frame;
    EXPECT_NEAR(m.centre_y(), 54, 18) << "frame " << frame;
  }
}
