#include "geometry/bird_mesh.h"

#include <algorithm>
#include <cmath>

#include "geometry/body_mesh.h"
#include "geometry/plumage.h"
#include "geometry/wing_mesh.h"
#include "motion/head_tail.h"

namespace wingbeat::geometry {

using motion::index;
using motion::Part;

BirdModel build_bird(const motion::Species& species) {
  const motion::Rig& rig = species.rig;
  const BirdLook look = look_for(species);
  const Planform plan(look, rig, species.span_m, species.aspect_ratio);
  const float shoulder_z = static_cast<float>(rig.pivot[index(Part::LeftArm1)].z);
  const WingStation root = plan.station(0);
  const BodyShape body = body_shape(rig, shoulder_z + root.le, shoulder_z + root.te);
  const HeadShape head = head_shape(look, rig);
  const BirdPlumage plumage = plumage_for(look, plan, body, head);
  const float shoulder_x = static_cast<float>(rig.pivot[index(Part::LeftArm1)].x);

  BirdModel m;
  m.parts[index(Part::Body)] = finish(build_body(body), plumage.body);
  m.parts[index(Part::Head)] = finish(build_head(look, rig, head), plumage.head);
  m.parts[index(Part::Tail)] = finish(build_tail(look, rig), plumage.tail);
  m.tail_fan_step = static_cast<float>(motion::kTailSpreadMax / kTailFanLevels);
  for (int k = 1; k <= kTailFanLevels; ++k)
    m.tail_fans.push_back(
        finish(build_tail(look, rig, m.tail_fan_step * static_cast<float>(k)), plumage.tail));
  m.parts[index(Part::LeftArm1)] = finish(build_arm1(plan, shoulder_x), plumage.arm1);
  m.parts[index(Part::LeftArm2)] = finish(build_arm2(plan), plumage.arm2);
  // The right wing is the left's mirror image, exactly, vertex for vertex.
  m.parts[index(Part::RightArm1)] = mirror_x(m.parts[index(Part::LeftArm1)]);
  m.parts[index(Part::RightArm2)] = mirror_x(m.parts[index(Part::LeftArm2)]);

  // Body plumage is matte; flight feathers have a little sheen; the head's
  // material also serves the beak, which is a touch glossier than feathers.
  m.materials[index(Part::Body)] = {0.03f, 0.65f};
  m.materials[index(Part::Tail)] = {0.035f, 0.55f};
  m.materials[index(Part::Head)] = {0.04f, 0.5f};
  for (Part p : {Part::LeftArm1, Part::LeftArm2, Part::RightArm1, Part::RightArm2})
    m.materials[index(p)] = {0.04f, 0.45f};
  return m;
}

int tail_fan_index(const BirdModel& model, double spread) {
  if (model.tail_fans.empty() || !(spread > 0)) return -1;
  const long k = std::lround(spread / model.tail_fan_step);
  return static_cast<int>(std::min<long>(k, static_cast<long>(model.tail_fans.size()))) - 1;
}

}  // namespace wingbeat::geometry
