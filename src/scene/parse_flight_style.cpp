// `flight_style` on [[bird]] and [flock] (issue 14, docs/motion-beyond.md).
#include <array>
#include <string_view>

#include "scene/parse_parts.h"

namespace wingbeat::scene::detail {

motion::FlightStyle read_flight_style(const TableReader& t, motion::Model model) {
  const auto name = t.string("flight_style");
  if (!name) return motion::FlightStyle::Auto;
  const auto style = motion::parse_flight_style(*name);
  if (!style) {
    constexpr auto kStyles = motion::names_of(motion::kFlightStyleNames);
    t.fail("flight_style", unknown_name_message("flight style", *name, kStyles));
  }
  // The paper's motion is its three modes and nothing else: an asked-for
  // style it cannot fly is an error rather than silently ignored.
  if (model != motion::Model::Natural && *style != motion::FlightStyle::Auto &&
      *style != motion::FlightStyle::Flap) {
    t.fail("flight_style", "\"" + std::string(*name) + "\" is flown by model \"natural\" only; " +
                               "model \"" + std::string(motion::model_name(model)) +
                               "\" flaps (use flight_style = \"flap\" or \"auto\")");
  }
  return *style;
}

}  // namespace wingbeat::scene::detail
