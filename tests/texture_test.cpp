// geometry::Texture::sample: bilinear between texel centres, with glTF's
// three wrap modes (§3.8.4), as the renderer reads a baseColorTexture.
#include "geometry/texture.h"

#include <gtest/gtest.h>

#include <cmath>

using wingbeat::geometry::Texture;
using wingbeat::geometry::Wrap;

namespace {

// 2 × 2 texels: black, red on the top row; green, white below.
Texture two_by_two(Wrap wrap) {
  Texture t;
  t.width = t.height = 2;
  t.texels = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1}};
  t.wrap_s = t.wrap_t = wrap;
  return t;
}

}  // namespace

TEST(Texture, TexelCentresGiveTheirOwnValues) {
  const Texture t = two_by_two(Wrap::Repeat);
  EXPECT_EQ(t.sample({0.25f, 0.25f}), glm::vec3(0, 0, 0));
  EXPECT_EQ(t.sample({0.75f, 0.25f}), glm::vec3(1, 0, 0));
  EXPECT_EQ(t.sample({0.25f, 0.75f}), glm::vec3(0, 1, 0));
  EXPECT_EQ(t.sample({0.75f, 0.75f}), glm::vec3(1, 1, 1));
}

TEST(Texture, BetweenCentresItBlendsLinearly) {
  const Texture t = two_by_two(Wrap::ClampToEdge);
  const glm::vec3 mid = t.sample({0.5f, 0.25f});  // halfway from black to red
  EXPECT_NEAR(mid.r, 0.5f, 1e-6f);
  EXPECT_NEAR(mid.g, 0.0f, 1e-6f);
  const glm::vec3 centre = t.sample({0.5f, 0.5f});  // the four texels' mean
  EXPECT_NEAR(centre.r, 0.5f, 1e-6f);
  EXPECT_NEAR(centre.g, 0.5f, 1e-6f);
  EXPECT_NEAR(centre.b, 0.25f, 1e-6f);
}

TEST(Texture, WrapModesAsGltfDefinesThem) {
  // u = 1.25 is texel 2.0 − 0.5 = column 2: column 0 under REPEAT, the last
  // column clamped, column 1 mirrored back.
  EXPECT_EQ(two_by_two(Wrap::Repeat).sample({1.25f, 0.25f}), glm::vec3(0, 0, 0));
  EXPECT_EQ(two_by_two(Wrap::ClampToEdge).sample({1.25f, 0.25f}), glm::vec3(1, 0, 0));
  EXPECT_EQ(two_by_two(Wrap::MirroredRepeat).sample({1.25f, 0.25f}), glm::vec3(1, 0, 0));
  EXPECT_EQ(two_by_two(Wrap::MirroredRepeat).sample({1.75f, 0.25f}), glm::vec3(0, 0, 0));
  EXPECT_EQ(two_by_two(Wrap::Repeat).sample({-0.25f, -0.25f}), glm::vec3(1, 1, 1));
}

TEST(Texture, NonFiniteCoordinatesStayInsideTheImage) {
  const Texture t = two_by_two(Wrap::Repeat);
  const glm::vec3 c = t.sample({std::nanf(""), 1e30f});
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(c[i] >= 0 && c[i] <= 1) << c[i];
}
