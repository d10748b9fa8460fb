// `wingbeat export --html`: one self-contained page that plays the exported
// flight with three.js (inlined) and a time slider. Open it from disk in any
// current browser; it fetches nothing.
#pragma once

#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace wingbeat::gltf {

struct WebPageDesc {
  std::string title;
  double start_s = 0, end_s = 0;          // the slider's range: the exported keys' times
  glm::dvec3 background{0.8, 0.85, 0.9};  // linear RGB (the scene's sky horizon)
};

// The page: the binary glTF and three.js as base64 blocks, turned into
// modules at load time. `#t=SECONDS` in the page's URL starts it paused there.
std::string web_page(const std::vector<unsigned char>& glb, const WebPageDesc& desc);

}  // namespace wingbeat::gltf
