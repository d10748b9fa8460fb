#include "app/colour_flags.h"

#include <cstdlib>
#include <filesystem>

#include "app/cli_error.h"

namespace wingbeat::app {

void ColourFlags::add_to(CLI::App& cmd) {
  cmd.add_option("--ocio-config", ocio_config,
                 "OpenColorIO config for PNG/JPEG/GIF (default: $OCIO, else wingbeat's own)");
  cmd.add_option("--view", view,
                 "view of the config's default display (wingbeat's: standard, filmic)");
  cmd.add_option("--look", look, "look of the config applied before the view");
}

image::DisplayTransform ColourFlags::resolve(const scene::SceneDesc& scene) const {
  image::DisplayChoice choice;
  std::string flag = "--ocio-config";
  if (ocio_config) {
    choice.config_path = *ocio_config;
  } else if (const char* env = std::getenv("OCIO"); env && *env) {
    choice.config_path = env;
    flag = "OCIO";
  }
  if (!choice.config_path.empty() && !std::filesystem::is_regular_file(choice.config_path))
    throw UsageError(flag + ": no such config file '" + choice.config_path + "'");
  if (view) {
    choice.view = *view;
  } else if (choice.config_path.empty()) {
    choice.view = scene.render.view;
  }
  choice.look = look.value_or("");
  try {
    return image::DisplayTransform::make(choice);
  } catch (const image::DisplayTransformError& e) {
    const std::string what = e.what();
    const std::string name = what.rfind("view", 0) == 0   ? "--view"
                             : what.rfind("look", 0) == 0 ? "--look"
                                                          : flag;
    throw UsageError(name + ": " + what);
  }
}

}  // namespace wingbeat::app
