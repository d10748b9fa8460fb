// [[prop]] tables: static glTF scenery placed in the scene (docs/gltf.md).
#include <array>
#include <unordered_map>

#include "scene/parse_parts.h"

namespace wingbeat::scene::detail {
namespace {

constexpr std::array<std::string_view, 5> kPropKeys = {"name", "mesh", "position", "rotation",
                                                       "scale"};
// A scene is hand-written scenery, not a level of a game: far fewer than this.
constexpr std::size_t kMaxProps = 10'000;
// Scales outside this make a prop smaller than a millimetre per metre of its
// file or larger than any scene (kMaxCoordinate).
constexpr double kMinScale = 1e-3, kMaxScale = 1e4;

glm::dvec3 read_scale(const TableReader& t) {
  const toml::node* node = t.find("scale");
  if (!node) return glm::dvec3(1);
  if (node->is_array()) return *t.vec3("scale", Range::closed(kMinScale, kMaxScale));
  return glm::dvec3(*t.number("scale", Range::closed(kMinScale, kMaxScale)));
}

PropDesc read_prop(const TableReader& t, std::size_t index) {
  PropDesc prop;
  prop.mesh = read_mesh(t);
  if (prop.mesh.path.empty()) t.fail_table("a prop needs mesh = \"file.glb\"");
  prop.position =
      t.vec3("position", Range::closed(-kMaxCoordinate, kMaxCoordinate)).value_or(glm::dvec3(0));
  // Degrees as written; any angle is a rotation, but 1e300° is a typo.
  prop.rotation_rad =
      t.vec3("rotation", Range::closed(-36000, 36000)).value_or(glm::dvec3(0)) * kRadiansPerDegree;
  prop.scale = read_scale(t);
  prop.name = read_name(t, "name", 64);
  if (prop.name.empty()) prop.name = "prop" + std::to_string(index);
  prop.pos = t.pos();
  return prop;
}

}  // namespace

void parse_props(const std::string& file, const toml::node& node, SceneDesc& scene) {
  const auto* props = node.as_array();
  if (!props) {
    throw scene_error(file, pos_of(node), "prop",
                      "expected an array of tables [[prop]], found " + describe(node));
  }
  if (props->size() > kMaxProps) {
    throw scene_error(
        file, pos_of(node), "prop",
        "at most " + std::to_string(kMaxProps) + " props, got " + std::to_string(props->size()));
  }
  std::unordered_map<std::string, std::size_t> name_index;
  for (std::size_t i = 0; i < props->size(); ++i) {
    const std::string path = index_path("prop", i);
    const TableReader t(file, expect_table(file, *props->get(i), path), path, kPropKeys);
    PropDesc prop = read_prop(t, i);
    const auto [it, inserted] = name_index.emplace(prop.name, i);
    if (!inserted) {
      t.fail("name", "\"" + printable(prop.name) + "\" is already the name of " +
                         index_path("prop", it->second));
    }
    scene.props.push_back(std::move(prop));
  }
}

}  // namespace wingbeat::scene::detail
