// The per-frame record of spec §10: one CSV row per bird per frame.
#pragma once

#include <string>
#include <string_view>

#include "motion/flight.h"

namespace wingbeat::motion {

// The fixed columns, in order.
std::string_view record_header();
std::string record_row(int frame, std::string_view bird, Model model, const Pose& pose);

}  // namespace wingbeat::motion
