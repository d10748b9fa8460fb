// The flight style a scene asks for (issue 14, docs/motion-beyond.md):
// `flight_style` on [[bird]] and [flock]. The natural model only; the paper
// model flaps as printed.
#pragma once

#include <optional>
#include <string_view>

#include "motion/names.h"
#include "motion/species.h"

namespace wingbeat::motion {

// Auto: the species' own at its speed (species_flight_style). FlapGlide:
// bouts of flapping and glides with the wings held out (plan_glides). Bound:
// bursts of beats and the wings folded (plan_bounds). Soar: the wings held
// out, beats only where the route climbs (plan_soaring).
enum class FlightStyle { Auto, Flap, FlapGlide, Bound, Soar };

inline constexpr NameTable<FlightStyle, 5> kFlightStyleNames = {
    {{FlightStyle::Auto, "auto"},
     {FlightStyle::Flap, "flap"},
     {FlightStyle::FlapGlide, "flap-glide"},
     {FlightStyle::Bound, "bound"},
     {FlightStyle::Soar, "soar"}}};

inline std::string_view flight_style_name(FlightStyle style) {
  return name_in(kFlightStyleNames, style);
}

inline std::optional<FlightStyle> parse_flight_style(std::string_view name) {
  return parse_in(kFlightStyleNames, name);
}

// Below this share of its cruise speed a small bird flap-glides rather than
// bounds (budgerigars, Tobalske & Dial 1994; starlings, Tobalske 1995).
inline constexpr double kSlowShareOfCruise = 0.7;

// What `auto` means for a species flying at `speed_mps` (docs/motion-beyond.md):
// gulls and buzzards flap-glide; the sparrow flap-glides when slow and bounds
// from 0.7 of its cruise speed on; the albatross soars; the pigeon flaps. A
// custom bird ("gull-custom") keeps its preset's style.
inline FlightStyle species_flight_style(const Species& species, double speed_mps) {
  const std::string_view preset = std::string_view(species.name).substr(0, species.name.find('-'));
  if (preset == "gull" || preset == "buzzard") return FlightStyle::FlapGlide;
  if (preset == "albatross") return FlightStyle::Soar;
  if (preset == "sparrow")
    return speed_mps < kSlowShareOfCruise * species.cruise_mps ? FlightStyle::FlapGlide
                                                               : FlightStyle::Bound;
  return FlightStyle::Flap;
}

}  // namespace wingbeat::motion
