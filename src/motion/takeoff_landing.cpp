#include "motion/takeoff_landing.h"

namespace wingbeat::motion {

Ends plan_ends(bool takeoff, bool landing, double length, double cruise) {
  Ends e;
  e.takeoff = takeoff;
  e.landing = landing;
  e.cruise = cruise;
  e.length = length;
  // Each end covers 2/3·U·T metres (the integral of U(1 − (1 − x)²));
  // a route shorter than the ends need shortens both alike.
  double seconds = kEndsSeconds;
  const int ends = int(takeoff) + int(landing);
  const double needed = 2.0 / 3.0 * cruise * seconds * ends;
  if (ends > 0 && needed > length) seconds *= length / needed;
  e.accel = takeoff ? seconds : 0;
  e.decel = landing ? seconds : 0;
  // Each end loses a third of its seconds against flying it at cruise.
  e.arrive = length / cruise + (e.accel + e.decel) / 3;
  return e;
}

double ends_distance(const Ends& e, double t, double& speed) {
  const double u = e.cruise;
  if (e.takeoff && t < e.accel) {
    if (t <= 0) {  // waiting at rest on the route's first point
      speed = 0;
      return 0;
    }
    const double y = 1 - t / e.accel;
    speed = u * (1 - y * y);
    return u * (t - e.accel / 3 * (1 - y * y * y));
  }
  if (e.landing && t > e.arrive - e.decel) {
    if (t >= e.arrive) {  // at rest on the route's last point
      speed = 0;
      return e.length;
    }
    const double r = e.arrive - t, y = 1 - r / e.decel;
    speed = u * (1 - y * y);
    return e.length - u * (r - e.decel / 3 * (1 - y * y * y));
  }
  speed = u;
  return u * (t - e.accel / 3);  // accel is 0 without a take-off
}

double ends_slowness(const Ends& e, double t, int& which) {
  which = 0;
  if (!e.active()) return 0;
  double speed = e.cruise;
  ends_distance(e, t, speed);
  if (speed >= e.cruise) return 0;
  which = e.takeoff && t < e.accel ? 1 : 2;
  return 1 - speed / e.cruise;
}

double ends_clock(const Ends& e, double t) {
  // ∫ w dt in closed form: w = (1 − t/T)² in a take-off, (1 − r/T)² in a
  // landing (r the time left to rest), 1 at rest.
  const double k = kEndsFrequency - 1;
  double clock = t;
  if (e.takeoff) {
    if (t <= 0) {
      clock += k * t;
    } else {
      const double y = 1 - std::min(t, e.accel) / e.accel;
      clock += k * e.accel / 3 * (1 - y * y * y);
    }
  }
  if (e.landing && t > e.arrive - e.decel) {
    if (t >= e.arrive) {
      clock += k * (e.decel / 3 + (t - e.arrive));
    } else {
      const double y = 1 - (e.arrive - t) / e.decel;
      clock += k * e.decel / 3 * y * y * y;
    }
  }
  return clock;
}

}  // namespace wingbeat::motion
