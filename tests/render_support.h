// What the render tests check the same way, written once.
#pragma once

#include <gtest/gtest.h>

#include "frames/frame_image.h"
#include "render/renderer.h"
#include "scene/scene_desc.h"

namespace wingbeat::testing {

// Frame `frame` of `sc` rendered with 1 and with 2 threads is the same to the
// bit in colour, ID and depth: every sample's random numbers come from a hash
// of (seed, frame, pixel, sample), never from a thread or a tile.
inline void expect_same_with_1_and_2_threads(scene::SceneDesc sc, int frame) {
  sc.render.threads = 1;
  render::Renderer one(sc);
  sc.render.threads = 2;
  render::Renderer two(sc);
  render::FrameTiming t;
  const image::FrameImage a = one.render_frame(frame, t), b = two.render_frame(frame, t);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.depth, b.depth);
}

}  // namespace wingbeat::testing
