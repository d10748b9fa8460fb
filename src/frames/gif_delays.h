// GIF frame delays. A GIF stores each frame's delay in whole hundredths of a
// second, so one delay for every frame cannot play 24 fps (100/24 = 4.17 cs:
// 4 cs plays 25 fps). OpenImageIO writes one delay for all frames; giflib
// stamps each frame's own.
#pragma once

#include <string>
#include <vector>

namespace wingbeat::image {

// The delays, in centiseconds, of `frames` frames at `fps`: frame i lasts
// from round(100·i/fps) to round(100·(i+1)/fps), so that every frame starts
// within half a hundredth of its true time and the clip lasts as long as it
// should (24 fps: 4, 4, 5, 4, 4, 4, ... — 25 cs every 6 frames). Above 50 fps
// the rule runs at 50 fps: browsers play delays under 2 cs at 10 cs.
std::vector<int> gif_delays_cs(double fps, int frames);

// Rewrites the GIF at `path` with frame i delayed delays_cs[i]; everything
// else (palettes, pixels, the loop) is kept. WriteError on failure.
void set_gif_delays(const std::string& path, const std::vector<int>& delays_cs);

// The delays of each frame of a GIF, in centiseconds (tests, and checks of a
// written preview). WriteError when it cannot be read.
std::vector<int> read_gif_delays(const std::string& path);

}  // namespace wingbeat::image
