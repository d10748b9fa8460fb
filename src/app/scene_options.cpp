#include "app/scene_options.h"

#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <functional>

#include "app/cli_error.h"
#include "app/mesh_hash.h"
#include "app/scene_warnings.h"
#include "frames/frame_pattern.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "util/limits.h"

namespace wingbeat::app {

std::optional<std::pair<long long, long long>> parse_resolution(const std::string& text) {
  // from_chars, not sscanf: "%d" on "99999999999" is undefined behaviour.
  const char* p = text.data();
  const char* end = text.data() + text.size();
  long long w = 0, h = 0;
  auto r = std::from_chars(p, end, w);
  if (r.ec != std::errc() || r.ptr == end || (*r.ptr != 'x' && *r.ptr != 'X')) return std::nullopt;
  r = std::from_chars(r.ptr + 1, end, h);
  if (r.ec != std::errc() || r.ptr != end) return std::nullopt;
  return std::pair{w, h};
}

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
    const auto size = parse_resolution(*resolution);
    if (!size)
      throw UsageError("--resolution: expected WxH such as 1920x1080, got '" + *resolution + "'");
    const auto [w, h] = *size;
    if (w < 1 || h < 1 || w > util::kMaxImageSide || h > util::kMaxImageSide)
      throw UsageError("--resolution: each side must be 1-16384, got " + *resolution);
    scene.render.width = static_cast<int>(w);
    scene.render.height = static_cast<int>(h);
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
    if (!ok)
      throw UsageError("--isa: expected sse2, sse4.2, avx, avx2 or avx512, got '" + *isa + "'");
    scene.render.isa = *isa;
  }
}

namespace {

// Where the clip's length comes from, so a wrong frame can be put right in
// whichever place is wrong.
std::string clip_length_source(const scene::SceneDesc& scene) {
  if (scene.duration_derived)
    return " (the clip lasts as long as its slowest bird's flight; " + scene.path + ")";
  std::string where = scene.path;
  if (scene.clip_pos.known())
    where +=
        ":" + std::to_string(scene.clip_pos.line) + ":" + std::to_string(scene.clip_pos.column);
  return " (the clip's length is set at " + where + ")";
}

}  // namespace

std::vector<int> frames_or_throw(const scene::SceneDesc& scene,
                                 const std::optional<std::string>& spec) {
  const int last = scene.clip.frame_count;
  try {
    return image::parse_frame_spec(spec.value_or("1-" + std::to_string(last)), 1, last);
  } catch (const image::FrameSpecError& e) {
    std::string message = std::string("--frames: ") + e.what();
    if (message.find("outside the clip") != std::string::npos) message += clip_length_source(scene);
    throw UsageError(message);
  }
}

int frame_or_throw(const scene::SceneDesc& scene, int frame, const std::string& flag) {
  const int last = scene.clip.frame_count;
  if (frame < 1 || frame > last)
    throw UsageError(flag + ": frame " + std::to_string(frame) +
                     " is outside the clip's frames 1-" + std::to_string(last) +
                     clip_length_source(scene));
  return frame;
}

namespace {

// Fewer birds plan in well under a second: no progress line for them.
constexpr std::size_t kPlanProgressBirds = 10'000;

scene::SceneDesc load_quietly_or_throw(const std::string& path) {
  // A large flock's simulation takes seconds: show it on a terminal, as a
  // line redrawn at each whole percent, and nothing in a log.
  scene::LoadOptions options;
  if (isatty(fileno(stderr))) {
    options.flock_progress = [last = -1](int step, int steps) mutable {
      const int percent = steps > 0 ? 100 * step / steps : 100;
      if (percent == last) return;
      last = percent;
      std::fprintf(stderr, "\rsimulating the flock: %3d %%%s", percent, step == steps ? "\n" : "");
      std::fflush(stderr);
    };
  }
  scene::SceneDesc scene;
  try {
    scene = scene::load_scene(path, options);
  } catch (const scene::SceneError& e) {
    throw UsageError(e.what());
  }
  return scene;
}

}  // namespace

scene::SceneDesc load_scene_or_throw(const std::string& path) {
  scene::SceneDesc scene = load_quietly_or_throw(path);
  print_scene_warnings(scene);
  hash_mesh_files(scene);
  return scene;
}

scene::SceneDesc load_scene_or_throw(const std::string& path,
                                     std::vector<motion::Flight>& planned) {
  scene::SceneDesc scene = load_quietly_or_throw(path);
  // A 100 000-bird flock's plans take seconds too: a terminal sees them.
  std::function<void(std::size_t, std::size_t)> progress;
  if (isatty(fileno(stderr)) && scene.birds.size() >= kPlanProgressBirds) {
    progress = [last = -1](std::size_t done, std::size_t total) mutable {
      const int percent = static_cast<int>(100 * done / total);
      if (percent == last) return;
      last = percent;
      std::fprintf(stderr, "\rplanning the birds: %3d %%%s", percent, done == total ? "\n" : "");
      std::fflush(stderr);
    };
  }
  planned = render::plan_flights(scene, progress);
  print_scene_warnings(scene, planned);
  hash_mesh_files(scene);
  return scene;
}

}  // namespace wingbeat::app
