// The flight style a scene asks for (issue 14, docs/motion-beyond.md):
// `flight_style` on [[bird]] and [flock]. The natural model only; the paper
// model flaps as printed.
#pragma once

#include <optional>
#include <string_view>

#include "motion/species.h"

namespace wingbeat::motion {

// Auto: the species' own (species_flight_style). FlapGlide: bouts of flapping
// and glides with the wings held out, planned by plan_glides().
enum class FlightStyle { Auto, Flap, FlapGlide };

inline std::string_view flight_style_name(FlightStyle style) {
  switch (style) {
    case FlightStyle::Auto:
      return "auto";
    case FlightStyle::Flap:
      return "flap";
    case FlightStyle::FlapGlide:
      return "flap-glide";
  }
  return "?";
}

inline std::optional<FlightStyle> parse_flight_style(std::string_view name) {
  for (FlightStyle s : {FlightStyle::Auto, FlightStyle::Flap, FlightStyle::FlapGlide})
    if (flight_style_name(s) == name) return s;
  return std::nullopt;
}

// What `auto` means for a species: gulls and buzzards flap-glide in cruise
// (docs/motion-beyond.md); the others flap until their own styles (bounding,
// soaring) are built. A custom bird ("gull-custom") keeps its preset's style.
inline FlightStyle species_flight_style(const Species& species) {
  const std::string_view preset = std::string_view(species.name).substr(0, species.name.find('-'));
  return preset == "gull" || preset == "buzzard" ? FlightStyle::FlapGlide : FlightStyle::Flap;
}

}  // namespace wingbeat::motion
