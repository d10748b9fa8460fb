// The checker ground filtered over each primary ray's footprint, so that
// squares smaller than a pixel fade to their mean instead of aliasing into
// moiré towards the horizon.
//
// The footprint comes from ray differentials as pbrt-v4 makes them
// (Camera::GenerateRayDifferential, then SurfaceInteraction::
// ComputeDifferentials): the rays half a pixel to the right and half a pixel
// down, met with the ground plane, give a box one pixel's footprint wide
// around each sample (pbrt scales by 1/√spp instead; why not: the .cpp). The
// checker is then box-filtered over that footprint in closed form (pbrt-v3's
// "closed-form box-filtered" checkerboard: the integral of a square wave is a
// ramp-and-step function).
#pragma once

#include <cstddef>
#include <glm/vec3.hpp>

#include "render/camera.h"
#include "render/environment.h"
#include "render/world.h"

namespace wingbeat::render {

// One pixel step on the film, as a change of the camera ray's direction
// scaled so that its component along `forward` is 1.
struct PixelFootprint {
  bool enabled = false;  // false: the unfiltered checker (a point sample)
  glm::vec3 forward{0, 0, 1};
  glm::vec3 step_x{0}, step_y{0};  // half a film pixel (x right, y down)
};

// The footprint of `camera`'s rays at `width`×`height`.
PixelFootprint pixel_footprint(const Camera& camera, int width, int height);

// The fraction of [x − r, x + r] that lies in odd cells (floor(t) odd):
// the box-filtered square wave. r ≥ 0; r = 0 gives the point value.
double odd_fraction(double x, double r);

// The ground's albedo seen by `prim` at the ground point `p`, averaged over
// the ray's footprint: env.ground_albedo(p) where the footprint lies inside
// one square, the squares' mean where it spans many or reaches the horizon.
glm::vec3 filtered_ground_albedo(const Environment& env, const PixelFootprint& fp, const Ray& prim,
                                 const glm::vec3& p);

// filtered_ground_albedo of n ≤ 4 points at once, to the bit: *out[i] for
// the ray *prim[i] meeting the ground at *p[i].
void filtered_ground_albedo4(const Environment& env, const PixelFootprint& fp,
                             const Ray* const* prim, const glm::vec3* const* p, int n,
                             glm::vec3* const* out);

// The ground's albedo of many lanes read from arrays, eight per step: lane
// i's primary ray left (ox, oy, oz)[i] along −(wx, wy, wz)[i] (w points to
// the eye) and met the ground at x[i], z[i]; where ground[i], (r, g, b)[i]
// become filtered_ground_albedo's value for it, to the bit, and elsewhere
// they are not written. The arrays hold count rounded up to eight lanes.
// In float (the footprint's ends within a few ulps of the double ones).
struct GroundLanes {
  size_t count = 0;
  const float *ox, *oy, *oz, *wx, *wy, *wz, *x, *z;
  const unsigned char* ground;
  float *r, *g, *b;
};
void filtered_ground_albedos(const Environment& env, const PixelFootprint& fp,
                             const GroundLanes& lanes);

}  // namespace wingbeat::render
