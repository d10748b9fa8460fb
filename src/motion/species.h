// Species presets (spec §11) and Pennycuick's wing-beat frequency.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "motion/rig.h"

namespace wingbeat::motion {

// The paper's three wing groups (§2.1); meshes and flight character follow it.
enum class WingGroup { Elliptical, LongNarrow, BroadSlotted };

struct Species {
  std::string name;
  WingGroup group = WingGroup::Elliptical;
  double mass_kg = 0;
  double span_m = 0;
  double aspect_ratio = 0;
  double wingbeat_hz = 0;
  double cruise_mps = 0;
  double max_bank_rad = 0;       // natural model clamps the coordinated-turn bank here
  double max_climb_rad = 0;      // natural model: the steepest climb its body takes
  double stroke_offset_rad = 0;  // natural model's dihedral offset on the arm1 flap (spec §3)
  // natural model's factor on the flap angles of eqs. 4.1–4.3 so that cruise
  // meets a Strouhal number of 0.2–0.3 (docs/motion-beyond.md); paper uses 1.
  double stroke_amplitude = 1;
  Rig rig;
};

std::span<const Species> species_presets();
const Species* find_species(std::string_view name);

inline constexpr double kGravity = 9.81;      // m/s²
inline constexpr double kAirDensity = 1.225;  // kg/m³

// Pennycuick 1996: f = m^(3/8) g^(1/2) b^(-23/24) S^(-1/3) rho^(-3/8), S = b²/AR.
double pennycuick_frequency(double mass_kg, double span_m, double aspect_ratio);

// A custom bird: a preset's shape (group, proportions) with its own mass, span
// and aspect ratio; its wing-beat frequency comes from Pennycuick's formula.
Species custom_species(const Species& base, double mass_kg, double span_m, double aspect_ratio);

}  // namespace wingbeat::motion
