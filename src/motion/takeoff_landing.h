// Take-off and landing (issue 14, docs/motion-beyond.md): the natural model's
// speed rises from rest at the route's first point to cruise, and falls to
// rest at its last point, as a function of time; the arc-length timing
// integrates it. While slow the bird beats faster and harder, its body
// pitched up; the landing ends in a flare.
#pragma once

#include <algorithm>

namespace wingbeat::motion {

// Pigeon take-off and landing (Berg & Biewener, J. Exp. Biol. 213, 2010):
// wing-beat frequency and downstroke amplitude are greatest in the first
// take-off beats and fall with each beat; the body angle rises by over 50°
// into a landing. The factors below apply at rest and fade with the speed
// (w = 1 − v/U); each is a design value within what that paper reports.
inline constexpr double kEndsSeconds = 1.2;                  // rest ↔ cruise (cruise by 1.5 s)
inline constexpr double kEndsFrequency = 1.3;                // wing-beat frequency at rest ×
inline constexpr double kEndsAmplitude = 1.2;                // inner-wing flap at rest ×
inline constexpr double kTakeoffPitch = 0.5235987755982988;  // 30° nose up at rest
inline constexpr double kLandingPitch = 1.0471975511965976;  // 60° nose up at rest
inline constexpr double kFlareSeconds = 0.5;                 // the flare pose blends in before rest
// The flare pose (docs/motion-beyond.md): the inner wing this far above the
// body's plane and swept forward, the hand in line with it, swept forward
// only as far as the wrist's joint closes (eq. 4.5's +2°, the hand's most
// forward sweep in flapping; EveryBird.WristLeavesNoGapWhenTheHandSweeps).
inline constexpr double kFlareElevation = 0.8726646259971648;   // 50°
inline constexpr double kFlareArm1Sweep = 0.5235987755982988;   // 30° forward
inline constexpr double kFlareArm2Sweep = 0.03490658503988659;  // 2° forward
inline constexpr double kSettleSeconds = 0.25;  // a derived clip shows the landed bird this long

// When the speed changes, planned once per flight (plan()).
struct Ends {
  bool takeoff = false, landing = false;
  double cruise = 0;            // U, m/s
  double length = 0;            // the route's arc length, m
  double accel = 0, decel = 0;  // seconds from rest to U and from U to rest
  double arrive = 0;            // clip time of coming to rest at the route's end
  bool active() const { return takeoff || landing; }
};

// The timing of a route of `length` m flown at `cruise` m/s: each end takes
// kEndsSeconds (less on a route too short for both, so the ends still meet).
Ends plan_ends(bool takeoff, bool landing, double length, double cruise);

// Seconds the route takes to fly with these ends, and a landed bird's
// kSettleSeconds on its perch (the clip's derived duration; its last frame
// then shows the bird at rest whatever the rounding to whole frames).
inline double ends_flight_seconds(const Ends& e) {
  return e.arrive + (e.landing ? kSettleSeconds : 0);
}

// Where along the route (metres) and how fast at clip time t: speed
// v = U(1 − (1 − x)²) over x = time from rest / the end's seconds, so the
// bird leaves and reaches rest with a finite acceleration (2U/T) and joins
// cruise with zero acceleration.
double ends_distance(const Ends& e, double t, double& speed);

// How slow the bird is at t, w = 1 − v/U ∈ [0, 1], and which end it is in
// (0 none, 1 take-off, 2 landing).
double ends_slowness(const Ends& e, double t, int& which);

// The wing-beat phase's clock: φ = 2π f · clock(t) + offset, with
// d clock/dt = 1 + (kEndsFrequency − 1)·w(t) (closed form of its integral).
double ends_clock(const Ends& e, double t);

// The flare weight: 0 until kFlareSeconds before rest, then a smoothstep to 1.
inline double flare_weight(const Ends& e, double t) {
  if (!e.landing) return 0;
  const double x = std::clamp((t - (e.arrive - kFlareSeconds)) / kFlareSeconds, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

}  // namespace wingbeat::motion
