#include "gltf/three_sources.h"

#include <string>

// The files go in verbatim with the assembler's .incbin (GCC and Clang on
// ELF): no generated megabyte-long C++ literal to compile. CMake passes
// WINGBEAT_THREE_DIR and rebuilds this file when any of them changes.
#define WINGBEAT_INCBIN(name, file)                                                     \
  asm(".pushsection .rodata\n.balign 16\n.global " #name "_start\n" #name               \
      "_start:\n.incbin \"" WINGBEAT_THREE_DIR file "\"\n.global " #name "_end\n" #name \
      "_end:\n.byte 0\n.popsection\n");                                                 \
  extern "C" const char name##_start[];                                                 \
  extern "C" const char name##_end[];

WINGBEAT_INCBIN(wingbeat_three_core, "/build/three.core.js")
WINGBEAT_INCBIN(wingbeat_three_module, "/build/three.module.js")
WINGBEAT_INCBIN(wingbeat_three_gltf_loader, "/examples/jsm/loaders/GLTFLoader.js")
WINGBEAT_INCBIN(wingbeat_three_bgu, "/examples/jsm/utils/BufferGeometryUtils.js")
WINGBEAT_INCBIN(wingbeat_three_skeleton, "/examples/jsm/utils/SkeletonUtils.js")
WINGBEAT_INCBIN(wingbeat_three_package, "/package.json")

namespace wingbeat::gltf {

namespace {

std::string_view between(const char* start, const char* end) {
  return {start, static_cast<std::size_t>(end - start)};
}

std::string_view package_version(std::string_view json) {
  const std::string_view key = "\"version\"";
  const std::size_t k = json.find(key);
  if (k == std::string_view::npos) return "?";
  const std::size_t open = json.find('"', k + key.size());
  const std::size_t close = open == std::string_view::npos ? open : json.find('"', open + 1);
  if (close == std::string_view::npos) return "?";
  return json.substr(open + 1, close - open - 1);
}

}  // namespace

const ThreeSources& three_sources() {
  static const ThreeSources sources{
      between(wingbeat_three_core_start, wingbeat_three_core_end),
      between(wingbeat_three_module_start, wingbeat_three_module_end),
      between(wingbeat_three_gltf_loader_start, wingbeat_three_gltf_loader_end),
      between(wingbeat_three_bgu_start, wingbeat_three_bgu_end),
      between(wingbeat_three_skeleton_start, wingbeat_three_skeleton_end),
      package_version(between(wingbeat_three_package_start, wingbeat_three_package_end))};
  return sources;
}

}  // namespace wingbeat::gltf
