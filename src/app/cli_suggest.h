// "did you mean" for the command line, as the scene file has for its keys:
// `wingbeat compare a b --fial 3` says "did you mean '--fail'?".
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace wingbeat::app {

// CLI11's message for a parse error, with a suggestion for each argument it
// did not expect that is close to an option of the chosen subcommand (or to
// a subcommand, when none was chosen).
std::string with_suggestions(const CLI::App& app, const CLI::ParseError& error);

}  // namespace wingbeat::app
