#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace wingbeat::app {
// `wingbeat farm SCENE --out PATTERN (--tasks N | --chunk K)`: the clip as a
// Slurm job array plus a check job (docs/farm.md); with --submit it is sent
// to sbatch, with --wait followed to the end.
std::function<int()> add_farm_command(CLI::App& app);
}  // namespace wingbeat::app
