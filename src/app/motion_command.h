#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace wingbeat::app {
// `wingbeat motion SCENE [--csv FILE] [--plot FILE.png]`: the per-frame
// record of spec §10 and the function-curve plot.
std::function<int()> add_motion_command(CLI::App& app);
}  // namespace wingbeat::app
