#include "app/app.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <functional>
#include <vector>

#include "app/bench_command.h"
#include "app/check_command.h"
#include "app/cli_error.h"
#include "app/cli_suggest.h"
#include "app/compare_command.h"
#include "app/farm_command.h"
#include "app/export_command.h"
#include "app/motion_command.h"
#include "app/render_command.h"
#include "app/still_command.h"
#include "figure/plot.h"
#include "figure/text.h"

namespace wingbeat::app {

int run(int argc, char** argv) {
  CLI::App app{"wingbeat: generated bird flight, ray-traced", "wingbeat"};
  app.set_version_flag("--version", std::string("wingbeat ") + WINGBEAT_VERSION);
  app.require_subcommand(1);
  std::vector<std::function<int()>> commands = {add_motion_command(app), add_render_command(app),
                                                add_still_command(app),  add_compare_command(app),
                                                add_bench_command(app),  add_check_command(app),
                                                add_farm_command(app),   add_export_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "wingbeat: error: %s\n", with_suggestions(app, e).c_str());
    return kBadInput;
  }
  try {
    for (auto& command : commands) {
      const int rc = command();
      if (rc >= 0) return rc;
    }
    return kBadInput;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kBadInput;
  } catch (const image::FontError& e) {
    std::fprintf(stderr, "wingbeat: error: %s\n", e.what());
    return kFailed;
  } catch (const image::PlotError& e) {
    std::fprintf(stderr, "wingbeat: error: %s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wingbeat: error: %s\n", e.what());
    return kFailed;
  }
}

}  // namespace wingbeat::app
