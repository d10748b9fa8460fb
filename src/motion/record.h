// The per-frame record of spec §10: one CSV row per bird per frame.
#pragma once

#include <string>
#include <string_view>

#include "motion/flight.h"

namespace wingbeat::motion {

// The fixed columns, in order.
std::string_view record_header();
// The last two columns, species and span_m, let a reader check spacing
// (docs/flocks.md) without the scene.
std::string record_row(int frame, std::string_view bird, Model model, const Pose& pose,
                       const Species& species);

}  // namespace wingbeat::motion
