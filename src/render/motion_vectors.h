// The vector pass: where each pixel's surface point is one frame later and
// one frame earlier, on screen. Not image differences: the point is carried
// on its bird part (the part's transform at the sample's time undone, the
// part's transform at frame ± 1 applied, from the motion core's poses) and
// projected with that frame's camera. Static surfaces (ground, route) move
// only with the camera; the sky gets no vector.
#pragma once

#include <array>
#include <vector>

#include "motion/rig.h"
#include "render/camera.h"
#include "render/compositing_film.h"
#include "render/world.h"

namespace wingbeat::render {

using PartPose = std::array<motion::RigidTransform, motion::kPartCount>;

struct MotionFrames {
  int width = 0, height = 0;
  // Per bird: its parts at the frame's shutter steps (what was traced), and
  // at the centres of the frame, the frame before and the frame after.
  const std::vector<std::array<PartSteps, motion::kPartCount>>* steps = nullptr;
  std::vector<PartPose> now, before, after;
  Camera camera_now, camera_before, camera_after;
};

// A part's transform at shutter time `time` ∈ [0, 1] from its evenly spaced
// steps: slerp of the rotations (the short way), lerp of the translations,
// as the Embree world interpolates them.
motion::RigidTransform transform_at(const PartSteps& steps, float time);

// 4 floats per pixel: forward.u, forward.v, backward.u, backward.v in pixels
// (Nuke's convention: u to the right, v up; forward = position one frame
// later − position now, backward = position one frame earlier − now).
std::vector<float> motion_vectors(const CompositingFilm& film, const MotionFrames& frames);

}  // namespace wingbeat::render
