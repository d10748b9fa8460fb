// How subcommands report failure: the exit codes of the `wingbeat` command.
#pragma once

#include <stdexcept>
#include <string>

namespace wingbeat::app {

enum ExitCode { kOk = 0, kFailed = 1, kBadInput = 2, kInterrupted = 130 };

// Bad arguments or a bad scene, found before any work: exit 2, nothing written.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Something went wrong while running (a frame failed to write): exit 1.
struct RunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace wingbeat::app
