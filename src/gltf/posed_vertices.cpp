#include "gltf/posed_vertices.h"

#include <cstdio>
#include <vector>

#include "geometry/bird_mesh.h"
#include "geometry/skin.h"

namespace wingbeat::gltf {

namespace {

void add_row(std::string& out, const std::string& bird, const char* part, double t, size_t v,
             const glm::dvec3& p) {
  char line[160];
  std::snprintf(line, sizeof line, ",%s,%.6f,%zu,%.9g,%.9g,%.9g\n", part, t, v, p.x, p.y, p.z);
  out += bird;
  out += line;
}

// The mesh the renderer instances for `part` at this pose: the tail's fan
// by the tail spread (render::World::update), the part's own mesh otherwise.
const geometry::Mesh& drawn_mesh(const geometry::BirdModel& model, size_t part, double spread) {
  if (part == static_cast<size_t>(motion::index(motion::Part::Tail))) {
    const int k = geometry::tail_fan_index(model, spread);
    if (k >= 0) return model.tail_fans[static_cast<size_t>(k)];
  }
  return model.parts[part];
}

void add_bird(std::string& out, const ExportBird& bird, double t) {
  const motion::Pose pose = motion::pose(*bird.flight, t);
  if (const geometry::Skin* skin = bird.model->skin.get()) {
    std::vector<float> p(skin->mesh.positions.size() * 3);
    std::vector<glm::vec3> n(skin->mesh.positions.size());
    geometry::pose_skin(*skin, pose.part_to_world, p.data(), n.data());
    for (size_t v = 0; v < n.size(); ++v)
      add_row(out, bird.name, "skin", t, v, glm::dvec3(p[3 * v], p[3 * v + 1], p[3 * v + 2]));
    return;
  }
  for (motion::Part part : motion::kParts) {
    const size_t i = static_cast<size_t>(motion::index(part));
    const geometry::Mesh& mesh = drawn_mesh(*bird.model, i, pose.state.tail_spread);
    const std::string name(motion::part_name(part));
    for (size_t v = 0; v < mesh.positions.size(); ++v)
      add_row(out, bird.name, name.c_str(), t, v,
              pose.part_to_world[i].apply(glm::dvec3(mesh.positions[v])));
  }
}

}  // namespace

std::string posed_vertices_csv(const ExportDesc& desc) {
  std::string out = "bird,part,time_s,vertex,x,y,z\n";
  for (double t : desc.times)
    for (const ExportBird& bird : desc.birds) add_bird(out, bird, t);
  return out;
}

}  // namespace wingbeat::gltf
