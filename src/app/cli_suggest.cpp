#include "app/cli_suggest.h"

#include <sstream>
#include <string_view>
#include <vector>

#include "scene/suggest.h"

namespace wingbeat::app {
namespace {

// "--name" and "-n" for every option of `app`.
void add_option_names(const CLI::App& app, std::vector<std::string>& names) {
  for (const CLI::Option* opt : app.get_options()) {
    for (const std::string& l : opt->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : opt->get_snames()) names.push_back("-" + s);
  }
}

}  // namespace

std::string with_suggestions(const CLI::App& app, const CLI::ParseError& error) {
  std::string message = error.what();
  if (!dynamic_cast<const CLI::ExtrasError*>(&error)) return message;
  // CLI11 lists the unexpected arguments after the colon, space-separated.
  const auto colon = message.find(": ");
  if (colon == std::string::npos) return message;
  std::vector<std::string> options, commands;
  const std::vector<CLI::App*> chosen = app.get_subcommands();
  for (const CLI::App* sub : chosen) add_option_names(*sub, options);
  add_option_names(app, options);
  for (const CLI::App* sub : app.get_subcommands({})) commands.push_back(sub->get_name());
  const auto views = [](const std::vector<std::string>& v) {
    return std::vector<std::string_view>(v.begin(), v.end());
  };
  const std::vector<std::string_view> option_views = views(options),
                                      command_views = views(commands);
  std::istringstream words(message.substr(colon + 2));
  std::string word, hints;
  while (words >> word) {
    const std::string flag = word.substr(0, word.find('='));  // --fial=3
    if (flag.size() > 1 && flag[0] == '-')
      hints += scene::did_you_mean(flag, option_views);
    else if (chosen.empty())
      hints += scene::did_you_mean(flag, command_views);
  }
  return message + hints;
}

}  // namespace wingbeat::app
