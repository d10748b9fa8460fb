// three.js (npm package `three`, pinned in tools/node/package-lock.json),
// built into the binary so that `wingbeat export --html` writes a page that
// needs nothing else: no network, no node_modules beside it.
#pragma once

#include <string_view>

namespace wingbeat::gltf {

struct ThreeSources {
  std::string_view core;                   // build/three.core.js
  std::string_view module;                 // build/three.module.js
  std::string_view gltf_loader;            // examples/jsm/loaders/GLTFLoader.js
  std::string_view buffer_geometry_utils;  // examples/jsm/utils/BufferGeometryUtils.js
  std::string_view skeleton_utils;         // examples/jsm/utils/SkeletonUtils.js
  std::string_view version;                // package.json's "version"
};

const ThreeSources& three_sources();

}  // namespace wingbeat::gltf
