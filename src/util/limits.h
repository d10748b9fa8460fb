// Limits every module agrees on.
#pragma once

namespace wingbeat::util {

// The largest image side, in pixels, that a scene, a flag or a still may ask
// for (16384² RGBA float with AOVs is about 9 GiB of film).
inline constexpr int kMaxImageSide = 16384;

}  // namespace wingbeat::util
