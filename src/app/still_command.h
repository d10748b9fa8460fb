#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace wingbeat::app {
// `wingbeat still SCENE... -o FILE --layout strobe|sheet|compare`: one image
// that shows a flight (a chronophotograph), a labelled sequence of frames, or
// birds, models and scenes side by side.
std::function<int()> add_still_command(CLI::App& app);
}  // namespace wingbeat::app
