#include "app/scene_options.h"

#include <cstdio>

#include "app/cli_error.h"
#include "scene/scene.h"

namespace wingbeat::app {

void QualityFlags::add_to(CLI::App& cmd) {
  cmd.add_option("--spp", spp, "samples per pixel (1-65536)");
  cmd.add_option("--resolution", resolution, "image size WxH, e.g. 1920x1080 (1-16384 a side)");
  cmd.add_option("--threads", threads, "render threads (0 = all cores)");
  cmd.add_option("--seed", seed, "random seed (0-4294967295)");
  cmd.add_option("--isa", isa, "pin Embree's ISA: sse2, sse4.2, avx, avx2, avx512");
}

void QualityFlags::apply(scene::SceneDesc& scene) const {
  if (spp) {
    if (*spp < 1 || *spp > 65536)
      throw UsageError("--spp: expected 1-65536, got " + std::to_string(*spp));
    scene.render.spp = *spp;
  }
  if (resolution) {
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(resolution->c_str(), "%dx%d%c", &w, &h, &tail) != 2)
      throw UsageError("--resolution: expected WxH such as 1920x1080, got '" + *resolution + "'");
    if (w < 1 || h < 1 || w > 16384 || h > 16384)
      throw UsageError("--resolution: each side must be 1-16384, got " + *resolution);
    scene.render.width = w;
    scene.render.height = h;
  }
  if (threads) {
    if (*threads < 0 || *threads > 1024)
      throw UsageError("--threads: expected 0-1024, got " + std::to_string(*threads));
    scene.render.threads = *threads;
  }
  if (seed) {
    if (*seed < 0 || *seed > 4294967295LL)
      throw UsageError("--seed: expected 0-4294967295, got " + std::to_string(*seed));
    scene.render.seed = static_cast<std::uint32_t>(*seed);
  }
  if (isa) {
    static const char* known[] = {"sse2", "sse4.2", "avx", "avx2", "avx512"};
    bool ok = false;
    for (const char* k : known) ok |= *isa == k;
    if (!ok) throw UsageError("--isa: expected sse2, sse4.2, avx, avx2 or avx512, got '" + *isa + "'");
    scene.render.isa = *isa;
  }
}

scene::SceneDesc load_scene_or_throw(const std::string& path) {
  try {
    return scene::load_scene(path);
  } catch (const scene::SceneError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace wingbeat::app
