// libFuzzer target: any bytes through the glTF readers (the rigid-parts
// bird and the [[prop]] scenery, docs/gltf.md). An ImportError is the expected way to reject input;
// anything else escaping, and any crash or sanitizer report, is a bug.
// tinygltf itself is Debian's shared library, not instrumented: coverage
// guides the fuzzer through wingbeat's own checks (accessors, hierarchy,
// parts, coordinates) on whatever tinygltf accepts.
#include <cstddef>
#include <cstdint>

#include "gltf/import_bird.h"
#include "gltf/import_prop.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)wingbeat::gltf::import_bird_from_memory(data, size, "");
  } catch (const wingbeat::gltf::ImportError&) {
  }
  try {
    (void)wingbeat::gltf::import_prop_from_memory(data, size, "");
  } catch (const wingbeat::gltf::ImportError&) {
  }
  return 0;
}
