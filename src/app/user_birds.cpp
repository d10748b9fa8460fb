#include "app/user_birds.h"

#include <map>

#include "app/mesh_messages.h"
#include "app/texture_decoder.h"
#include "gltf/import_bird.h"

namespace wingbeat::app {

UserModels load_user_birds(scene::SceneDesc& sc) {
  UserModels models(sc.birds.size());
  // Birds naming one file (a flock) share one model: the renderer makes one
  // prototype of it, as for a species.
  std::map<std::pair<std::string, double>, std::shared_ptr<gltf::ImportedBird>> loaded;
  for (std::size_t b = 0; b < sc.birds.size() && b < sc.bird_meshes.size(); ++b) {
    const scene::UserMesh& mesh = sc.bird_meshes[b];
    if (mesh.path.empty()) continue;
    motion::Species& species = sc.birds[b].species;
    const double span = mesh.span_given ? species.span_m : 0.0;
    auto& bird = loaded[{mesh.path, span}];
    if (!bird) {
      try {
        bird =
            std::make_shared<gltf::ImportedBird>(gltf::import_bird(mesh.path, texture_decoder()));
      } catch (const gltf::ImportError& e) {
        throw mesh_error(sc.path, mesh, e.what());
      }
      if (span > 0) gltf::rescale(*bird, span);
      for (const std::string& w : bird->warnings) print_mesh_warning(sc.path, mesh, w);
    }
    species.rig = bird->rig;
    species.span_m = bird->span_m;
    models[b] = std::shared_ptr<const geometry::BirdModel>(bird, &bird->model);
  }
  return models;
}

}  // namespace wingbeat::app
