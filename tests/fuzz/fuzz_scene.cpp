// libFuzzer target: any bytes through parse_scene. A SceneError is the
// expected way to reject input; anything else escaping, and any crash or
// sanitizer report, is a bug.
//
// A [flock] with behaviour "flock" is simulated while it is parsed: 1000
// birds for 4 s (scenes/flock_1000.toml, a seed) take about a second in a
// Release build and over libFuzzer's 10 s budget instrumented. The simulation
// is not a parser and its cost is bounded by the scene format's own
// bird-seconds limit (tests/flock_*_test.cpp measure it), so each input runs
// at most kFuzzSteps of it: every flock still goes through validation,
// placement, the path and its first steps.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scene/scene.h"

namespace {

constexpr int kFuzzSteps = 8;  // of the simulation's 1/40 s steps

struct EnoughSteps {};  // thrown by the progress hook, caught below

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  wingbeat::scene::LoadOptions options;
  options.flock_progress = [](int step, int) {
    if (step >= kFuzzSteps) throw EnoughSteps{};
  };
  try {
    (void)wingbeat::scene::parse_scene(text, "fuzz.toml", options);
  } catch (const wingbeat::scene::SceneError&) {
  } catch (const EnoughSteps&) {
  }
  return 0;
}
