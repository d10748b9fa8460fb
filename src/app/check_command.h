#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "app/frame_check.h"
#include "scene/scene_desc.h"

namespace wingbeat::app {

// `wingbeat check PATTERN --scene SCENE`: which frames of a sequence on disk
// are whole and were made with this scene and these flags (a farm's last
// job, or a wrangler's question). Exit 0 all whole, 1 otherwise, 2 bad input.
std::function<int()> add_check_command(CLI::App& app);

// The check itself, for `farm --wait` too: one line per frame that is not
// whole (unless `quiet`), a summary line naming the frames to render again,
// the JSON report when asked. kOk when every frame is whole, kFailed if not.
// `display`: the view PNG/TIFF/JPEG frames must have gone through.
int check_sequence(const scene::SceneDesc& scene, const std::vector<int>& frames,
                   const std::string& pattern, const image::DisplayTransform& display, bool quiet,
                   const std::optional<std::string>& json);

}  // namespace wingbeat::app
