// [clip]: name, frame rate and length.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include "scene/parse_parts.h"

namespace wingbeat::scene::detail {
namespace {

constexpr std::array<std::string_view, 4> kClipKeys = {"name", "fps", "duration", "frames"};

// The frame count for a clip that plays `seconds` (see SceneDesc::clip).
// Checked before rounding so that a huge duration cannot overflow lround.
std::optional<int> frames_for(double seconds, double fps) {
  const double n = seconds * fps;
  if (!(n <= static_cast<double>(kMaxFrames) + 0.5)) return std::nullopt;
  return std::max(2, static_cast<int>(std::lround(n)));
}

std::string too_long(double seconds, double fps) {
  return format_number(seconds) + " s at " + format_number(fps) + " fps is more than " +
         std::to_string(kMaxFrames) + " frames";
}

}  // namespace

ClipInput read_clip(const std::string& file, const toml::node* node) {
  ClipInput in;
  in.pos = {1, 1};
  if (!node) return in;
  const TableReader t(file, expect_table(file, *node, "clip"), "clip", kClipKeys);
  in.pos = t.pos();
  if (t.has("duration") && t.has("frames")) {
    t.fail("frames", "give either clip.duration or clip.frames, not both");
  }
  in.fps = t.number("fps", Range::closed(1, 1000)).value_or(24);
  in.duration = t.number("duration", Range::above(0));
  in.frames = t.integer("frames", 2, kMaxFrames);
  if (t.has("duration")) in.pos = t.pos("duration");
  if (t.has("frames")) in.pos = t.pos("frames");
  if (in.duration && !frames_for(*in.duration, in.fps)) {
    t.fail("duration", too_long(*in.duration, in.fps));
  }
  const std::string name = read_name(t, "name", 128);
  if (t.has("name")) {
    // The name becomes a folder of the default output pattern.
    if (name == "." || name == ".." || name.find_first_of("/\\") != std::string::npos) {
      t.fail("name", "must be usable as a folder name (no '/', '\\', '.' or '..'), found \"" +
                         printable(name) + "\"");
    }
    in.name = name;
  }
  return in;
}

void finish_clip(const std::string& file, const ClipInput& in,
                 const std::vector<BirdTiming>& timing, SceneDesc& scene) {
  scene.name = in.name.value_or(std::filesystem::path(file).stem().string());
  if (scene.name.empty()) scene.name = "scene";
  scene.clip.fps = in.fps;
  scene.clip_pos = in.pos;
  if (in.frames) {
    scene.clip.frame_count = static_cast<int>(*in.frames);
  } else if (in.duration) {
    scene.clip.frame_count = *frames_for(*in.duration, in.fps);
  } else {
    // As long as the slowest bird takes to fly its route. Birds that fly a
    // route at a speed (natural, keyframe) decide when there are any: a paper
    // bird's uniform timing fits any length, and its 5 s would send a faster
    // natural bird off the end of its route for the rest of the clip.
    const bool any_route = std::any_of(timing.begin(), timing.end(),
                                       [](const BirdTiming& b) { return b.flies_route; });
    const auto longest = std::max_element(timing.begin(), timing.end(),
                                          [any_route](const BirdTiming& a, const BirdTiming& b) {
                                            if (any_route && a.flies_route != b.flies_route)
                                              return !a.flies_route;
                                            return a.seconds < b.seconds;
                                          });
    const BirdTiming t = longest != timing.end() ? *longest : BirdTiming{kPaperSeconds, {}, ""};
    const auto frames = frames_for(t.seconds, in.fps);
    if (!frames) {
      throw scene_error(file, t.pos, t.path,
                        "flying this route takes " + too_long(t.seconds, in.fps) +
                            "; set clip.duration or clip.frames");
    }
    scene.clip.frame_count = *frames;
    scene.duration_derived = true;
  }
}

}  // namespace wingbeat::scene::detail
