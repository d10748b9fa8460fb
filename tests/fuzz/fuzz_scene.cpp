// libFuzzer target: any bytes through parse_scene. A SceneError is the
// expected way to reject input; anything else escaping, and any crash or
// sanitizer report, is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)wingbeat::scene::parse_scene(text, "fuzz.toml");
  } catch (const wingbeat::scene::SceneError&) {
  }
  return 0;
}
