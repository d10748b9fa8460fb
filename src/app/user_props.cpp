#include "app/user_props.h"

#include <map>

#include "app/mesh_messages.h"
#include "app/texture_decoder.h"
#include "gltf/import_prop.h"

namespace wingbeat::app {

UserProps load_user_props(const scene::SceneDesc& sc) {
  UserProps props(sc.props.size());
  std::map<std::string, std::shared_ptr<const geometry::PropModel>> loaded;
  for (std::size_t i = 0; i < sc.props.size(); ++i) {
    const scene::UserMesh& mesh = sc.props[i].mesh;
    auto& model = loaded[mesh.path];
    if (!model) {
      gltf::ImportedProp prop;
      try {
        prop = gltf::import_prop(mesh.path, texture_decoder());
      } catch (const gltf::ImportError& e) {
        throw mesh_error(sc.path, mesh, e.what());
      }
      for (const std::string& w : prop.warnings) print_mesh_warning(sc.path, mesh, w);
      model = std::make_shared<const geometry::PropModel>(std::move(prop.model));
    }
    props[i] = model;
  }
  return props;
}

}  // namespace wingbeat::app
