// The top level of a scene file: which tables exist, and the order they are
// read in (birds before the clip length and the camera, which depend on them).
#include <array>

#include "scene/content_hash.h"
#include "scene/parse_parts.h"
#include "scene/scene.h"
#include "scene/text_check.h"
#include "scene/toml_guard.h"

namespace wingbeat::scene {
namespace detail {

const toml::table& expect_table(const std::string& file, const toml::node& node,
                                const std::string& path) {
  const auto* table = node.as_table();
  if (!table) {
    throw scene_error(file, pos_of(node), path, "expected a table, found " + describe(node));
  }
  return *table;
}

}  // namespace detail

namespace {

constexpr std::array<std::string_view, 10> kTables = {"clip", "bird", "flock",  "prop",   "camera",
                                                      "sun",  "sky",  "ground", "render", "output"};

// A syntax error's description is the parser's; keep it on one line.
std::string one_line(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return out;
}

toml::table parse_toml(std::string_view text, const std::string& file) {
  if (const auto problem = find_unsafe_toml(text)) {
    throw scene_error(file, problem->pos, "syntax", problem->message);
  }
  try {
    return toml::parse(text, std::string_view(file));
  } catch (const toml::parse_error& e) {
    const SourcePos pos{e.source().begin.line, e.source().begin.column};
    throw scene_error(file, pos, "syntax", one_line(e.description()));
  }
}

}  // namespace

SceneDesc parse_scene(std::string_view text, const std::string& file, const LoadOptions& options) {
  using namespace detail;
  if (text.size() > kMaxSceneBytes) {
    throw scene_error(file, {}, "",
                      "larger than 4 MiB (" + std::to_string(text.size()) + " bytes); not a scene");
  }
  if (const auto problem = text_problem(text)) throw scene_error(file, {}, "", *problem);

  const toml::table root = parse_toml(text, file);
  const TableReader top(file, root, "", kTables);

  SceneDesc scene;
  scene.path = file;
  scene.content_hash = content_hash(root);
  const ClipInput clip = read_clip(file, top.find("clip"));
  std::vector<BirdTiming> timing;
  if (const auto* birds = top.find("bird")) parse_birds(file, *birds, scene, timing);
  if (const auto* flock = top.find("flock"))
    parse_flock(file, *flock, scene, timing, clip, options.flock_progress);
  if (scene.birds.empty()) {
    throw scene_error(file, {1, 1}, "bird",
                      "the scene has no birds; add a [[bird]] table or a [flock]");
  }
  if (const auto* props = top.find("prop")) parse_props(file, *props, scene);
  finish_clip(file, clip, timing, scene);
  parse_camera(file, top.find("camera"), scene);
  parse_sun(file, top.find("sun"), scene.sun);
  parse_sky(file, top.find("sky"), scene.sky);
  parse_ground(file, top.find("ground"), scene.ground);
  parse_render(file, top.find("render"), scene.render);
  parse_output(file, top.find("output"), scene.name, scene.output);
  return scene;
}

}  // namespace wingbeat::scene
