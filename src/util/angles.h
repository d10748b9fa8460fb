// Degrees and radians, one definition for every module (the constants were
// written as kDeg in seven files, some 180/π and some π/180).
#pragma once

#include <cmath>
#include <numbers>

namespace wingbeat::util {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
// The float constant as float arithmetic gives it (π_f / 180), which is what
// the meshes have always used: not the rounded double.
inline constexpr float kRadPerDegF = std::numbers::pi_v<float> / 180;
inline constexpr double kTurn = 2 * std::numbers::pi;

// An angle into [0, 2π): wing-beat phases, bird phase offsets, the sun's
// azimuth. fmod is exact, so an angle already in range comes back unchanged
// (the scene once added 2π and took fmod again, which rounds it).
inline double wrap_turn(double a) {
  if (a >= 0 && a < kTurn) return a;
  double p = std::fmod(a, kTurn);
  if (p < 0) p += kTurn;
  return p >= kTurn ? 0.0 : p;  // −tiny + 2π rounds to 2π
}

}  // namespace wingbeat::util
