#include "motion/species.h"

#include <array>
#include <cmath>

#include "util/angles.h"

namespace wingbeat::motion {
namespace {

constexpr double kDeg = util::kRadPerDeg;

struct PresetRow {
  const char* name;
  WingGroup group;
  double mass, span, ar, hz, cruise, max_bank_deg, offset_deg, body_length, hand_fraction;
  double amplitude;      // Strouhal correction (docs/motion-beyond.md)
  double max_climb_deg;  // docs/motion-beyond.md, "Limits"
};

// Spec §11. Max bank, max climb and stroke offset are design values: small
// birds turn and climb hard, albatross and buzzard hold their wings in a
// shallower V and climb on the wind more than on their muscles.
constexpr std::array<PresetRow, 5> kRows = {{
    {"sparrow", WingGroup::Elliptical, 0.028, 0.24, 5.5, 14, 10, 65, 25, 0.15, 0.55, 1.6, 60},
    {"pigeon", WingGroup::Elliptical, 0.30, 0.67, 7, 7, 12, 60, 25, 0.32, 0.55, 1.25, 60},
    {"gull", WingGroup::LongNarrow, 1.1, 1.4, 9, 3.6, 12, 50, 20, 0.55, 0.52, 1.25, 40},
    {"albatross", WingGroup::LongNarrow, 8.5, 3.1, 15, 2.6, 15, 40, 12, 1.1, 0.5, 1.055, 25},
    {"buzzard", WingGroup::BroadSlotted, 0.85, 1.2, 5.6, 3.6, 10, 45, 15, 0.52, 0.48, 1.25, 40},
}};

Species from_row(const PresetRow& r) {
  // The Strouhal factor deepens the inner wing's stroke (eq. 4.1 reaches
  // −60°·amplitude); the offset rises by half the added depth so the stroke
  // keeps its centre and the hand wing does not swing under the body.
  return Species{.name = r.name,
                 .group = r.group,
                 .mass_kg = r.mass,
                 .span_m = r.span,
                 .aspect_ratio = r.ar,
                 .wingbeat_hz = r.hz,
                 .cruise_mps = r.cruise,
                 .max_bank_rad = r.max_bank_deg * kDeg,
                 .max_climb_rad = r.max_climb_deg * kDeg,
                 .stroke_offset_rad = (r.offset_deg + 30.0 * (r.amplitude - 1.0)) * kDeg,
                 .stroke_amplitude = r.amplitude,
                 .rig = make_rig(r.span, r.body_length, r.hand_fraction)};
}

const std::array<Species, 5>& presets() {
  static const std::array<Species, 5> all = [] {
    std::array<Species, 5> a;
    for (size_t i = 0; i < kRows.size(); ++i) a[i] = from_row(kRows[i]);
    return a;
  }();
  return all;
}

}  // namespace

std::span<const Species> species_presets() {
  return presets();
}

const Species* find_species(std::string_view name) {
  for (const Species& s : presets())
    if (s.name == name) return &s;
  return nullptr;
}

double pennycuick_frequency(double mass_kg, double span_m, double aspect_ratio) {
  const double area = span_m * span_m / aspect_ratio;
  return std::pow(mass_kg, 3.0 / 8.0) * std::sqrt(kGravity) * std::pow(span_m, -23.0 / 24.0) *
         std::pow(area, -1.0 / 3.0) * std::pow(kAirDensity, -3.0 / 8.0);
}

Species custom_species(const Species& base, double mass_kg, double span_m, double aspect_ratio) {
  Species s = base;
  s.name = base.name + "-custom";
  s.mass_kg = mass_kg;
  s.span_m = span_m;
  s.aspect_ratio = aspect_ratio;
  s.wingbeat_hz = pennycuick_frequency(mass_kg, span_m, aspect_ratio);
  // Same proportions as the preset, scaled to the new span.
  const double scale = span_m / base.span_m;
  const double hand = base.rig.arm2_length / (base.rig.arm1_length + base.rig.arm2_length);
  s.rig = make_rig(span_m, base.rig.body_length * scale, hand);
  return s;
}

}  // namespace wingbeat::motion
