#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace wingbeat::app {
// `wingbeat compare A B`: image regression against a reference, with
// idiff's thresholds and exit codes. Returns the action to run once the
// command line parsed.
std::function<int()> add_compare_command(CLI::App& app);
}  // namespace wingbeat::app
