#include "motion/record.h"

#include <cstdio>

#include "motion/world_attitude.h"
#include "util/angles.h"

namespace wingbeat::motion {
namespace {

constexpr double kDeg = util::kDegPerRad;

void append(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, ",%.10g", v == 0 ? 0.0 : v);  // no "-0"
  out += buf;
}

void append(std::string& out, const glm::dvec3& v) {
  append(out, v.x);
  append(out, v.y);
  append(out, v.z);
}

// The columns of issue 14 after §10's and species, span_m: style, the head's
// world attitude, the tail's joint, the limit flag and the flap amplitude.
void append_beyond(std::string& row, const Pose& pose) {
  const BirdState& s = pose.state;
  row += ',';
  row += style_name(s.style);
  const WorldAttitude head = world_attitude(pose.part_to_world[index(Part::Head)].rotation);
  append(row, head.yaw * kDeg);
  append(row, head.pitch * kDeg);
  append(row, head.roll * kDeg);
  append(row, s.tail_pitch * kDeg);
  append(row, s.tail_spread * kDeg);
  row += s.limited ? ",1" : ",0";
  append(row, s.amplitude);
}

}  // namespace

std::string_view record_header() {
  return "frame,time_s,bird,model,mode,from_mode,alpha,phase_deg,"
         "x,y,z,speed,heading_deg,climb_deg,bank_deg,"
         "arm1_flap_deg,arm2_flap_deg,arm1_sweep_deg,arm2_sweep_deg,"
         "tip_l_x,tip_l_y,tip_l_z,tip_r_x,tip_r_y,tip_r_z,species,span_m,"
         "style,head_yaw_deg,head_pitch_deg,head_roll_deg,tail_pitch_deg,tail_spread_deg,"
         "limited,amplitude";
}

std::string record_row(int frame, std::string_view bird, Model model, const Pose& pose,
                       const Species& species) {
  const BirdState& s = pose.state;
  std::string row = std::to_string(frame);
  append(row, s.time);
  row += ',';
  row += bird;
  row += ',';
  row += model_name(model);
  row += ',';
  row += mode_name(s.mode);
  row += ',';
  if (s.from_mode) row += mode_name(*s.from_mode);
  append(row, s.alpha);
  append(row, s.phase * kDeg);
  append(row, s.position);
  append(row, s.speed);
  append(row, s.heading * kDeg);
  append(row, s.climb * kDeg);
  append(row, s.bank * kDeg);
  append(row, s.left_wing.arm1_flap * kDeg);
  append(row, s.left_wing.arm2_flap * kDeg);
  append(row, s.left_wing.arm1_sweep * kDeg);
  append(row, s.left_wing.arm2_sweep * kDeg);
  append(row, pose.tip_left);
  append(row, pose.tip_right);
  row += ',';
  row += species.name;
  append(row, species.span_m);
  append_beyond(row, pose);
  return row;
}

}  // namespace wingbeat::motion
