#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace wingbeat::app {
// `wingbeat bench [SCENE]`: the renderer's speed against Embree's own limit
// on one frame, flock updates, motion alone, thread scaling and the peak
// memory of a 1000-bird flock (docs/performance.md). Returns the action to
// run once the command line parsed.
std::function<int()> add_bench_command(CLI::App& app);
}  // namespace wingbeat::app
