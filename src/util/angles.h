// Degrees and radians, one definition for every module (the constants were
// written as kDeg in seven files, some 180/π and some π/180).
#pragma once

#include <numbers>

namespace wingbeat::util {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
// The float constant as float arithmetic gives it (π_f / 180), which is what
// the meshes have always used: not the rounded double.
inline constexpr float kRadPerDegF = std::numbers::pi_v<float> / 180;

}  // namespace wingbeat::util
