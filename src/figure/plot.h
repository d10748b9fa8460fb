// The function-curve plot an animator reads (`wingbeat motion SCENE --plot
// FILE.png`): stacked panels of joint angles over one shared time axis, with
// the motion modes shaded behind the curves.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "frames/frame_image.h"

namespace wingbeat::image {

struct PlotSeries {
  std::string name;
  std::array<float, 3> color;  // sRGB-encoded [0, 1], as colour pickers give it
  std::vector<double> values;  // degrees, one per PlotData::time_s; NaN leaves a gap
};

struct PlotPanel {
  std::string title;
  std::string y_label;  // empty: "degrees"
  std::vector<PlotSeries> series;
};

// A stretch of the clip in one motion mode: "level", "ascent", "descent",
// "keyframe", or a blend written "level→ascent" (or "level->ascent").
struct ModeSpan {
  double t0 = 0, t1 = 0;  // seconds
  std::string mode;
};

struct PlotData {
  std::string title;
  std::vector<double> time_s;
  std::vector<PlotPanel> panels;  // drawn top to bottom
  std::vector<ModeSpan> modes;
  // The flight styles (docs/motion-beyond.md): "flap", "glide", "bound",
  // "soar", ... — a band of their own under the modes' names, in every panel.
  std::vector<ModeSpan> styles;
};

struct PlotSize {
  int width = 1600, height = 1000;
};

struct PlotError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Throws PlotError for inconsistent data or a size too small for the panels,
// FontError when the label font is missing.
FrameImage draw_plot(const PlotData& data, const PlotSize& size = {});

// draw_plot, written with write_frame (atomically; PNG is the usual format).
void write_plot(const std::string& path, const PlotData& data, const PlotSize& size = {});

}  // namespace wingbeat::image
