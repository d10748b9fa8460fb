// What the add_*_command functions register the same way: a scene file as the
// first argument, the --frames option, and the function app.cpp calls, which
// runs the command when it was the one given (-1 otherwise).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace wingbeat::app {

// `wingbeat NAME SCENE ...`: the subcommand with its required scene file.
inline CLI::App* add_scene_command(CLI::App& app, const std::string& name,
                                   const std::string& description, std::string& scene) {
  CLI::App* cmd = app.add_subcommand(name, description);
  cmd->add_option("scene", scene, "scene file (TOML)")->required();
  return cmd;
}

// --frames, described as `what` followed by the spec's forms.
inline void add_frames_option(CLI::App& cmd, std::optional<std::string>& frames,
                              const std::string& what) {
  cmd.add_option("--frames", frames, what + ": 1-120, 1-120x4, 1,5,10-20");
}

// The command's entry for app.cpp: run(args) if `cmd` was parsed, else -1.
template <class Args>
std::function<int()> run_if_given(const CLI::App* cmd, std::shared_ptr<Args> args,
                                  int (*run)(const Args&)) {
  return [cmd, args = std::move(args), run]() -> int { return cmd->parsed() ? run(*args) : -1; };
}

}  // namespace wingbeat::app
