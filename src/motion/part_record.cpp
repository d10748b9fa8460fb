#include "motion/part_record.h"

#include <cstdio>

namespace wingbeat::motion {

std::string_view part_record_header() {
  return "frame,time_s,bird,part,x,y,z,qw,qx,qy,qz";
}

std::string part_record_rows(int frame, std::string_view bird, const Pose& pose) {
  std::string out;
  for (Part part : kParts) {
    const RigidTransform& w = pose.part_to_world[static_cast<size_t>(index(part))];
    char buf[256];
    // %.10g: well below the 1e-4 m and 0.05° an importer is held to.
    std::snprintf(buf, sizeof buf, ",%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", w.translation.x,
                  w.translation.y, w.translation.z, w.rotation.w, w.rotation.x, w.rotation.y,
                  w.rotation.z);
    out += std::to_string(frame);
    char t[32];
    std::snprintf(t, sizeof t, ",%.10g,", pose.state.time);
    out += t;
    out += bird;
    out += ',';
    out += part_name(part);
    out += buf;
  }
  return out;
}

}  // namespace wingbeat::motion
