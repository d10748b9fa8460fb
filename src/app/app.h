#pragma once

namespace wingbeat::app {
// The `wingbeat` command: parses the command line and runs a subcommand.
int run(int argc, char** argv);
}  // namespace wingbeat::app
