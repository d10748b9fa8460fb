#include "render/framing.h"

namespace wingbeat::render {

Bounds framing_bounds(const scene::SceneDesc& scene, const std::vector<PropPlacement>& props) {
  std::vector<motion::Flight> flights;
  for (const motion::FlightDesc& d : scene.birds) flights.push_back(motion::plan(d, scene.clip));
  Bounds b = flight_bounds(flights);
  // As the Renderer does: a drawn control polygon must fit too.
  if (scene.render.draw_route && scene.render.draw_control_points)
    for (const motion::Flight& f : flights)
      for (const glm::dvec3& p : f.route.control_points()) b.add(p);
  add_prop_bounds(b, props);
  return b;
}

void add_prop_bounds(Bounds& bounds, const std::vector<PropPlacement>& props) {
  for (const PropPlacement& place : props)
    for (const geometry::PropPiece& piece : place.model->pieces)
      for (const glm::vec3& v : piece.mesh.positions)
        bounds.add(glm::dvec3(place.to_world * glm::dvec4(glm::dvec3(v), 1.0)));
}

scene::CameraDesc fixed_camera_for(const scene::CameraDesc& desc, const Bounds& bounds,
                                   double aspect) {
  const Camera view = auto_frame(desc, bounds, aspect);
  scene::CameraDesc fixed = desc;
  fixed.mode = scene::CameraDesc::Mode::Fixed;
  fixed.auto_frame = false;
  fixed.position = view.position;
  fixed.look_at = view.position + view.forward * glm::length(bounds.center() - view.position);
  return fixed;
}

}  // namespace wingbeat::render
