#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace wingbeat::app {
// `wingbeat render SCENE`: the frame sequence. Returns the action to run once
// the command line parsed.
std::function<int()> add_render_command(CLI::App& app);
}  // namespace wingbeat::app
