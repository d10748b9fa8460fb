#include "figure/plot_modes.h"

namespace wingbeat::image {

ModeStyle mode_style(std::string_view mode) {
  if (mode == "level") return {{0.878f, 0.922f, 0.976f}, {0.200f, 0.345f, 0.565f}};
  if (mode == "ascent") return {{0.886f, 0.957f, 0.875f}, {0.192f, 0.447f, 0.200f}};
  if (mode == "descent") return {{0.992f, 0.906f, 0.827f}, {0.627f, 0.325f, 0.075f}};
  if (mode == "keyframe") return {{0.929f, 0.898f, 0.965f}, {0.420f, 0.298f, 0.600f}};
  // The flight styles (docs/motion-beyond.md): flapping white, the held
  // wings in stronger shades than the modes' so the two bands read apart.
  if (mode == "flap") return {{1.000f, 1.000f, 1.000f}, {0.300f, 0.300f, 0.300f}};
  if (mode == "glide") return {{0.780f, 0.890f, 0.960f}, {0.090f, 0.290f, 0.470f}};
  if (mode == "bound") return {{0.980f, 0.800f, 0.800f}, {0.560f, 0.120f, 0.120f}};
  if (mode == "soar") return {{0.820f, 0.930f, 0.830f}, {0.120f, 0.380f, 0.160f}};
  if (mode == "takeoff" || mode == "landing")
    return {{0.990f, 0.900f, 0.700f}, {0.530f, 0.330f, 0.020f}};
  return {{0.925f, 0.925f, 0.925f}, {0.350f, 0.350f, 0.350f}};
}

std::optional<std::pair<std::string, std::string>> split_blend(std::string_view mode) {
  for (std::string_view arrow : {std::string_view("\u2192"), std::string_view("->")}) {
    const std::size_t at = mode.find(arrow);
    if (at != std::string_view::npos)
      return std::pair{std::string(mode.substr(0, at)),
                       std::string(mode.substr(at + arrow.size()))};
  }
  return std::nullopt;
}

}  // namespace wingbeat::image
