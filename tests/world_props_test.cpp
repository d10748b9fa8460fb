// Static props in the Embree world (embree_props.cpp): a placed piece is hit
// where its placement puts it, with its own colour and a world-space normal,
// it casts shadows, and it never hides a bird part's identity (a prop's
// geometry IDs must not be read as bird parts, nor the reverse).
#include <gtest/gtest.h>

#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>

#include "figure/panel_grid.h"
#include "frames/frame_reader.h"
#include "geometry/bird_mesh.h"
#include "geometry/prop_model.h"
#include "motion/species.h"
#include "render/renderer.h"
#include "render/world.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace wingbeat;

namespace {

// A unit square in the file's x-y plane facing +Z, coloured `c`.
geometry::PropModel square(const glm::vec3& c) {
  geometry::PropPiece piece;
  piece.mesh.positions = {{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0.5f, 0.5f, 0}, {-0.5f, 0.5f, 0}};
  piece.mesh.normals.assign(4, glm::vec3(0, 0, 1));
  piece.mesh.colors.assign(4, c);
  piece.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  piece.material.roughness = 0.25f;
  return {{piece}};
}

render::Ray ray(glm::vec3 org, glm::vec3 dir) {
  render::Ray r;
  r.org = org;
  r.dir = glm::normalize(dir);
  return r;
}

}  // namespace

TEST(WorldProps, PlacedPieceIsHitWhereItsPlacementPutsIt) {
  const geometry::PropModel red = square({0.8f, 0.1f, 0.1f});
  render::WorldDesc desc;
  // Turned 90° about +Y (its face now looks down +X), scaled 4x, 10 m up.
  const glm::dmat4 place = glm::translate(glm::dmat4(1), glm::dvec3(5, 10, 0)) *
                           glm::rotate(glm::dmat4(1), glm::radians(90.0), glm::dvec3(0, 1, 0)) *
                           glm::scale(glm::dmat4(1), glm::dvec3(4));
  desc.props = {{&red, place}};
  desc.threads = 1;
  render::World world(desc);
  world.update({});

  render::SurfaceHit hit;
  ASSERT_TRUE(world.intersect(ray({20, 11.5f, 1.5f}, {-1, 0, 0}), hit));
  EXPECT_EQ(hit.kind, render::SurfaceHit::Kind::Prop);
  EXPECT_EQ(hit.prop, 0);
  EXPECT_NEAR(hit.t, 15.0f, 1e-4f);
  EXPECT_NEAR(hit.normal.x, 1.0f, 1e-5f);  // the file's +Z turned to +X
  EXPECT_NEAR(hit.albedo.r, 0.8f, 1e-6f);
  EXPECT_NEAR(hit.roughness, 0.25f, 1e-6f);
  // 4 m wide: 2.1 m off centre misses, 1.9 m hits.
  EXPECT_FALSE(world.intersect(ray({20, 10, 2.1f}, {-1, 0, 0}), hit));
  EXPECT_TRUE(world.intersect(ray({20, 10, 1.9f}, {-1, 0, 0}), hit));
  // A shadow ray through it is blocked; one beside it is not.
  render::Ray shadow = ray({0, 10, 0}, {1, 0, 0});
  EXPECT_TRUE(world.occluded(shadow));
  shadow.org.y = 12.5f;
  EXPECT_FALSE(world.occluded(shadow));
}

TEST(WorldProps, PropsAndBirdPartsKeepTheirIdentities) {
  const geometry::BirdModel gull = geometry::build_bird(*motion::find_species("gull"));
  const geometry::PropModel a = square({0.1f, 0.8f, 0.1f}), b = square({0.1f, 0.1f, 0.8f});
  render::WorldDesc desc;
  desc.birds = {&gull, &gull};
  desc.props = {{&a, glm::translate(glm::dmat4(1), glm::dvec3(0, 0, -20))},
                {&b, glm::translate(glm::dmat4(1), glm::dvec3(3, 0, -20))}};
  desc.threads = 1;
  render::World world(desc);
  std::vector<std::array<render::PartSteps, motion::kPartCount>> poses(2);
  for (size_t bird = 0; bird < 2; ++bird)
    for (auto& steps : poses[bird]) {
      motion::RigidTransform at;
      at.translation = glm::dvec3(bird == 0 ? -3 : 6, 0, -5);
      steps = {at};
    }
  world.update(poses);

  render::SurfaceHit hit;
  ASSERT_TRUE(world.intersect(ray({3, 0, 0}, {0, 0, -1}), hit));
  EXPECT_EQ(hit.kind, render::SurfaceHit::Kind::Prop);
  EXPECT_EQ(hit.prop, 1);
  EXPECT_NEAR(hit.albedo.b, 0.8f, 1e-6f);
  ASSERT_TRUE(world.intersect(ray({0, 0, 0}, {0, 0, -1}), hit));
  EXPECT_EQ(hit.prop, 0);
  EXPECT_NEAR(hit.albedo.g, 0.8f, 1e-6f);
  // The gull's body sits at (6, 0, -5), in front of nothing but sky.
  ASSERT_TRUE(world.intersect(ray({6, 0, 0}, {0, 0, -1}), hit));
  EXPECT_EQ(hit.kind, render::SurfaceHit::Kind::Bird);
  EXPECT_EQ(hit.bird, 1);
}

// A prop is scenery the birds fly about: the auto-framed camera (fixed, no
// position given) keeps it in view with the birds.
TEST(WorldProps, AutoFramedCameraKeepsThePropsInView) {
  const scene::SceneDesc sc = scene::parse_scene(R"(
[clip]
frames = 2
[[bird]]
position = [0, 3, 0]
[[prop]]
mesh = "square.glb"
position = [40, 12, 0]
scale = 10
[camera]
mode = "fixed"
[render]
resolution = [320, 180]
)",
                                                 "props.toml");
  const auto model = std::make_shared<const geometry::PropModel>(square({0.5f, 0.5f, 0.5f}));
  glm::dvec2 px;
  auto in_view = [&](const render::Camera& cam, const glm::dvec3& p) {
    return cam.project(p, 320, 180, px) && px.x >= 0 && px.x <= 320 && px.y >= 0 && px.y <= 180;
  };
  const glm::dvec3 far_corner(40, 17, 0);  // the square's top, 10 m wide at (40, 12, 0)
  // Without the prop's model the camera frames the bird alone; with it, both.
  const render::Camera alone = render::Renderer(sc).camera_for_frame(1);
  EXPECT_FALSE(in_view(alone, far_corner));
  const render::Camera both = render::Renderer(sc, {}, {}, {model}).camera_for_frame(1);
  EXPECT_TRUE(in_view(both, far_corner)) << px.x << ", " << px.y;
  EXPECT_TRUE(in_view(both, glm::dvec3(0, 3, 0)));
  EXPECT_TRUE(in_view(both, glm::dvec3(35, 7, 0)));
}

// `still --layout compare` frames every panel with one camera by default
// (--framing shared): the props are in that framing as in the renderer's own
// auto framing. Two gulls flap in place 2 m apart and the tower of
// scenes/props (12 m tall) stands 20 m ahead of them, off to the side of the
// view of the gulls alone: each panel shows the tower
// (its brick-red pixels) beside its gull (the ID pass).
TEST(WorldProps, SharedComparisonFramingKeepsThePropsInView) {
  namespace fs = std::filesystem;
  const fs::path dir = wingbeat::testing::test_case_dir("world_props");
  fs::copy_file(wingbeat::testing::source_path("scenes/props/tower.glb"), dir / "tower.glb");
  wingbeat::testing::write_text(dir / "s.toml",
                                "[clip]\nframes = 3\n"
                                "[[bird]]\nname = \"a\"\nspecies = \"gull\"\nposition = [0, 4, 0]\n"
                                "[[bird]]\nname = \"b\"\nspecies = \"gull\"\nposition = [0, 4, 2]\n"
                                "[[prop]]\nmesh = \"tower.glb\"\nposition = [0, 0, 20]\n"
                                "[camera]\nmode = \"fixed\"\n[ground]\nkind = \"none\"\n"
                                "[render]\nresolution = [640, 360]\nspp = 4\n");
  const std::string out = (dir / "c.exr").string();
  const wingbeat::testing::CommandRun r = wingbeat::testing::run_wingbeat(
      "still " + (dir / "s.toml").string() + " -o " + out + " --layout compare --frame 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const image::FrameImage img = image::read_frame(out);
  const image::GridLayout g = image::grid_layout(2, 320, 180, 2, 0, true);
  for (const image::PanelRect& p : g.panels) {
    int tower = 0, bird = 0;
    for (int y = p.y; y < p.y + p.height; ++y)
      for (int x = p.x; x < p.x + p.width; ++x) {
        const size_t i = size_t(y) * size_t(img.width) + size_t(x);
        bird += img.id[i] > 0;
        // Brick red, where the sky is blue-grey and the gulls grey-white.
        tower += img.id[i] == 0 && img.rgba[4 * i] > 1.5f * img.rgba[4 * i + 2];
      }
    EXPECT_GT(bird, 0);
    EXPECT_GT(tower, 50) << "panel at x " << p.x;
  }
}
