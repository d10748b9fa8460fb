// The batched poses (pose_batch.h) in Highway's portable SIMD, compiled once
// per x86 target (AVX-512, AVX2, SSE4 and the x86-64 baseline's one-lane
// fallback) and dispatched at run time, as src/render picks its AVX paths: the binary still runs on
// any x86-64. Every step repeats pose()'s own operations in the same order (this file is compiled
// without FMA contraction), so a lane gives pose()'s bits: fast::sincos and fast::atan2
// (fast_math.h) lane by lane, glm's quaternion products as glm writes them, the joints, blends and
// kinematics of flight.cpp, head_tail.cpp and wingbeat.cpp.
#ifndef HWY_DISABLED_TARGETS
// SSSE3 adds nothing over SSE2 here; AVX3_DL nothing over AVX3.
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_AVX3_DL)
#endif
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "motion/pose_batch.cpp"
#include "motion/pose_batch.h"

#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numbers>

#include "motion/glide_plan.h"
#include "motion/head_tail.h"
#include "motion/mode_choice.h"
#include "motion/phase.h"
#include "util/angles.h"

HWY_BEFORE_NAMESPACE();
namespace wingbeat::motion::HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;
constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);
constexpr double kPi = std::numbers::pi;

// One double per lane, for moving values between lanes and structs.
struct alignas(64) Column {
  double v[kMaxLanes];
};

HWY_INLINE V K(double c) {
  return hn::Set(D(), c);
}
HWY_INLINE V load(const Column& c) {
  return hn::Load(D(), c.v);
}
HWY_INLINE void store(const V& v, Column& c) {
  hn::Store(v, D(), c.v);
}
// std::clamp(v, lo, hi) and std::max(a, b) exactly (which argument wins a tie).
HWY_INLINE V clamp(const V& v, const V& lo, const V& hi) {
  return hn::IfThenElse(v < lo, lo, hn::IfThenElse(hi < v, hi, v));
}
HWY_INLINE V max_of(const V& a, const V& b) {
  return hn::IfThenElse(a < b, b, a);
}
HWY_INLINE M signbit(const V& v) {
  const hn::RebindToSigned<D> di;
  return hn::RebindMask(D(), hn::BitCast(di, v) < hn::Zero(di));
}

struct Vec3 {
  V x, y, z;
};
struct Quat {
  V w, x, y, z;
};

// fast::sincos (fdlibm's kernels, Cody–Waite reduction), lane by lane.
HWY_INLINE V kernel_sin(const V& x) {
  const V z = x * x;
  const V r = K(8.33333333332248946124e-03) +
              z * (K(-1.98412698298579493134e-04) +
                   z * (K(2.75573137070700676789e-06) +
                        z * (K(-2.50507602534068634195e-08) + z * K(1.58969099521155010221e-10))));
  return x + x * z * (K(-1.66666666666666324348e-01) + z * r);
}
HWY_INLINE V kernel_cos(const V& x) {
  const V z = x * x;
  const V r =
      z *
      (K(4.16666666666666019037e-02) +
       z * (K(-1.38888888888741095749e-03) +
            z * (K(2.48015872894767294178e-05) +
                 z * (K(-2.75573143513906633035e-07) +
                      z * (K(2.08757232129817482790e-09) + z * K(-1.13596475577881948265e-11))))));
  const V hz = K(0.5) * z;
  const V w = K(1.0) - hz;
  return w + (((K(1.0) - w) - hz) + z * r);
}
HWY_INLINE void sincos(const V& x, V& s, V& c) {
  constexpr double kShift = 6755399441055744.0;  // 1.5·2⁵²: k in the mantissa's low bits
  const V shifted = x * K(2 / kPi) + K(kShift);
  const V k = shifted - K(kShift);
  const V r = (x - k * K(1.57079632673412561417e+00)) - k * K(6.07710050650619224932e-11);
  const hn::RebindToSigned<D> di;
  const auto quadrant = hn::And(hn::BitCast(di, shifted), hn::Set(di, 3));
  const M odd = hn::RebindMask(D(), hn::And(quadrant, hn::Set(di, 1)) == hn::Set(di, 1));
  const M s_negative = hn::RebindMask(D(), hn::And(quadrant, hn::Set(di, 2)) == hn::Set(di, 2));
  const M c_negative = hn::RebindMask(
      D(), hn::And(hn::Add(quadrant, hn::Set(di, 1)), hn::Set(di, 2)) == hn::Set(di, 2));
  const V sr = kernel_sin(r), cr = kernel_cos(r);
  const V s0 = hn::IfThenElse(odd, cr, sr), c0 = hn::IfThenElse(odd, sr, cr);
  s = hn::IfThenElse(s_negative, hn::Neg(s0), s0);
  c = hn::IfThenElse(c_negative, hn::Neg(c0), c0);
}
// The sine and cosine of `angle`, or exactly (0, 1) where it is 0, as
// axis_rotation and joint_rotation skip the call.
HWY_INLINE void sincos_or_identity(const V& angle, V& s, V& c) {
  const M zero = angle == hn::Zero(D());
  // Every lane 0 (a level or climbing wing's sweeps): no sincos at all.
  if (hn::AllTrue(D(), zero)) {
    s = hn::Zero(D()), c = K(1.0);
    return;
  }
  sincos(angle, s, c);
  s = hn::IfThenZeroElse(zero, s);
  c = hn::IfThenElse(zero, K(1.0), c);
}

// fast::atan: each interval's t = (p·a − q)/(r + s·a) with the interval's
// coefficients, the same operations as its own formula.
HWY_INLINE V atan_poly(const V& t) {
  const V z = t * t, w = z * z;
  const V s1 =
      z *
      (K(3.33333333333329318027e-01) +
       w * (K(1.42857142725034663711e-01) +
            w * (K(9.09088713343650656196e-02) +
                 w * (K(6.66107313738753120669e-02) +
                      w * (K(4.97687799461593236017e-02) + w * K(1.62858201153657823623e-02))))));
  const V s2 =
      w * (K(-1.99999999998764832476e-01) +
           w * (K(-1.11111104054623557880e-01) +
                w * (K(-7.69187620504482999495e-02) +
                     w * (K(-5.83357013379057348645e-02) + w * K(-3.65315727442169155270e-02)))));
  return t * (s1 + s2);
}
HWY_INLINE V atan(const V& x) {
  const V a = hn::Abs(x);
  const M small = a < K(0.4375), id0 = a < K(0.6875), id1 = a < K(1.1875), id2 = a < K(2.4375);
  auto pick = [&](double c0, double c1, double c2, double c3) {
    return hn::IfThenElse(id0, K(c0),
                          hn::IfThenElse(id1, K(c1), hn::IfThenElse(id2, K(c2), K(c3))));
  };
  const V p = pick(2.0, 1.0, 1.0, 0.0), q = pick(1.0, 1.0, 1.5, 1.0);
  const V r0 = pick(2.0, 1.0, 1.0, 0.0), s0 = pick(1.0, 1.0, 1.5, 1.0);
  const V hi = pick(4.63647609000806093515e-01, 7.85398163397448278999e-01,
                    9.82793723247329054082e-01, 1.57079632679489655800e+00);
  const V lo = pick(2.26987774529616870924e-17, 3.06161699786838301793e-17,
                    1.39033110312309984516e-17, 6.12323399573676603587e-17);
  const V t = hn::IfThenElse(small, a, (p * a - q) / (r0 + s0 * a));
  const V poly = atan_poly(t);
  const V r = hn::IfThenElse(small, a - poly, hi - ((poly - lo) - t));
  return hn::IfThenElse(x < hn::Zero(D()), hn::Neg(r), r);
}
// fast::atan2 for finite arguments.
HWY_INLINE V atan2(const V& y, const V& x) {
  const V zero = hn::Zero(D());
  const V a = atan(hn::Abs(y / x));
  const V general = hn::IfThenElse(x > zero, hn::IfThenElse(y > zero, a, hn::Neg(a)),
                                   hn::IfThenElse(y > zero, K(kPi) - a, a - K(kPi)));
  const V on_y_zero = hn::IfThenElse(signbit(x), hn::CopySign(K(kPi), y), y);
  const V on_x_zero =
      hn::IfThenElse(y == zero, on_y_zero, hn::IfThenElse(y > zero, K(kPi / 2), K(-kPi / 2)));
  return hn::IfThenElse(x == zero, on_x_zero, hn::IfThenElse(y == zero, on_y_zero, general));
}
HWY_INLINE V asin(const V& x) {
  return atan2(x, hn::Sqrt((K(1.0) - x) * (K(1.0) + x)));
}

// glm's quaternion product and rotation of a vector, term for term.
HWY_INLINE Quat mul(const Quat& p, const Quat& q) {
  return {
      p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z, p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y,
      p.w * q.y + p.y * q.w + p.z * q.x - p.x * q.z, p.w * q.z + p.z * q.w + p.x * q.y - p.y * q.x};
}
HWY_INLINE Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y};
}
HWY_INLINE Vec3 rotate(const Quat& q, const Vec3& v) {
  const Vec3 qv{q.x, q.y, q.z};
  const Vec3 uv = cross(qv, v), uuv = cross(qv, uv);
  const V two = K(2.0);
  return {v.x + ((uv.x * q.w) + uuv.x) * two, v.y + ((uv.y * q.w) + uuv.y) * two,
          v.z + ((uv.z * q.w) + uuv.z) * two};
}
HWY_INLINE Vec3 add(const Vec3& a, const Vec3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
// flight.cpp's rotate_x_axis, z_rotation_times and mirror.
HWY_INLINE Vec3 rotate_x_axis(const Quat& q, const V& a) {
  const V uv_y = q.z * a, uv_z = hn::Neg(a * q.y);
  const V uuv_x = q.y * uv_z - uv_y * q.z, uuv_y = hn::Neg(uv_z * q.x), uuv_z = q.x * uv_y;
  const V two = K(2.0);
  return {a + uuv_x * two, (uv_y * q.w + uuv_y) * two, (uv_z * q.w + uuv_z) * two};
}
HWY_INLINE Quat z_rotation_times(const V& a, const V& b, const Quat& q) {
  return {a * q.w - b * q.z, a * q.x - b * q.y, a * q.y + b * q.x, a * q.z + b * q.w};
}
HWY_INLINE Quat mirror(const Quat& q) {
  return {q.w, q.x, hn::Neg(q.y), hn::Neg(q.z)};
}

// axis_rotation about a coordinate axis (ax, ay, az), as glm's angleAxis.
HWY_INLINE Quat axis_rotation(const V& angle, double ax, double ay, double az) {
  V s, c;
  const V half = angle * K(0.5);
  const M zero = angle == hn::Zero(D());
  if (hn::AllTrue(D(), zero)) return {K(1.0), K(ax) * half, K(ay) * half, K(az) * half};
  sincos(half, s, c);
  s = hn::IfThenElse(zero, half, s);
  c = hn::IfThenElse(zero, K(1.0), c);
  return {c, K(ax) * s, K(ay) * s, K(az) * s};
}
HWY_INLINE Quat body_rotation(const V& heading, const V& climb, const V& bank) {
  return mul(mul(axis_rotation(heading, 0, 1, 0), axis_rotation(hn::Neg(climb), 1, 0, 0)),
             axis_rotation(bank, 0, 0, 1));
}
// attitude.h's body_rotation from a direction of travel.
HWY_INLINE Quat body_rotation(const Vec3& d, const V& h, const V& bank) {
  const V cos_h = d.z / h, sin_h = d.x / h;
  const M forward = cos_h >= hn::Zero(D());
  const V ch_f = hn::Sqrt(K(0.5) * (K(1.0) + cos_h));
  const V sh_b = hn::CopySign(hn::Sqrt(K(0.5) * (K(1.0) - cos_h)), d.x);
  const V ch = hn::IfThenElse(forward, ch_f, sin_h / (K(2.0) * sh_b));
  const V sh = hn::IfThenElse(forward, sin_h / (K(2.0) * ch_f), sh_b);
  const V cc = hn::Sqrt(K(0.5) * (K(1.0) + h));
  const V sc = hn::Neg(d.y) / (K(2.0) * cc);
  const V w = ch * cc, x = ch * sc, y = sh * cc, z = hn::Neg(sh * sc);
  V sb, cb;
  sincos_or_identity(bank * K(0.5), sb, cb);
  return {w * cb - z * sb, x * cb + y * sb, y * cb - x * sb, w * sb + z * cb};
}

struct Angles {
  V arm1_flap, arm2_flap, arm1_sweep, arm2_sweep;
};
struct Arms {
  Quat arm1, arm2;
};

// wingbeat.cpp's equations on a wrapped phase, every mode's, picked per lane.
struct ModeAngles {
  Angles level, ascent, descent;
};
HWY_INLINE ModeAngles mode_angles(const V& p, const V& sin_p) {
  const M first = p < K(kPi);
  auto split = [&](double a, double b) { return hn::IfThenElse(first, K(a), K(b)) * sin_p; };
  const V g = split(-kPi / 3.0, -kPi / 6.0);               // eq. 4.2
  const V h = split(-4.0 * kPi / 9.0, -5.0 * kPi / 18.0);  // eq. 4.3
  const V flutter1 = K(util::kRadPerDeg) * sin_p;          // eq. 4.4
  const V flutter2 = split(-kPi / 36.0, -kPi / 90.0);      // eq. 4.5
  // eq. 4.1, the trapezoid (with the fix of its last piece).
  const V trapezoid =
      hn::IfThenElse(p < K(kPi / 2), hn::Zero(D()),
                     hn::IfThenElse(p < K(kPi), K(-(2.0 / 3.0)) * p + K(kPi / 3.0),
                                    hn::IfThenElse(p < K(3 * kPi / 2), K(-kPi / 3.0),
                                                   K(2.0 / 3.0) * p - K((4.0 / 3.0) * kPi))));
  const V zero = hn::Zero(D());
  return {{trapezoid, g, zero, zero}, {g, h, zero, zero}, {zero, zero, flutter1, flutter2}};
}
// One mode per lane (0 level, 1 ascent, 2 descent), the flaps times amplitude.
HWY_INLINE Angles pick_mode(const ModeAngles& m, const V& mode, const V& amplitude) {
  const M ascent = mode == K(1.0), descent = mode == K(2.0);
  auto pick = [&](const V& l, const V& a, const V& d) {
    return hn::IfThenElse(ascent, a, hn::IfThenElse(descent, d, l));
  };
  return {pick(m.level.arm1_flap, m.ascent.arm1_flap, m.descent.arm1_flap) * amplitude,
          pick(m.level.arm2_flap, m.ascent.arm2_flap, m.descent.arm2_flap),
          pick(m.level.arm1_sweep, m.ascent.arm1_sweep, m.descent.arm1_sweep),
          pick(m.level.arm2_sweep, m.ascent.arm2_sweep, m.descent.arm2_sweep)};
}

// wingbeat.h's joint_rotation for the left wing: q_sweep · q_flap.
HWY_INLINE Quat joint_rotation(const V& flap, const V& sweep) {
  V sf, cf, ss, cs;
  sincos_or_identity(K(1.0) * flap * K(0.5), sf, cf);
  sincos_or_identity(K(-1.0) * sweep * K(0.5), ss, cs);
  return {cs * cf, ss * sf, ss * cf, cs * sf};
}
HWY_INLINE Arms joints_of(const Angles& a) {
  return {joint_rotation(a.arm1_flap, a.arm1_sweep), joint_rotation(a.arm2_flap, a.arm2_sweep)};
}
HWY_INLINE V dot(const Quat& a, const Quat& b) {
  return (a.w * b.w + a.x * b.x) + (a.y * b.y + a.z * b.z);
}
// eq. 4.10 with the hemisphere fix (wingbeat.cpp's nlerp).
HWY_INLINE Quat nlerp(const Quat& qa, const Quat& qb0, const V& alpha) {
  const M flip = dot(qa, qb0) < hn::Zero(D());
  auto f = [&](const V& c) { return hn::IfThenElse(flip, hn::Neg(c), c); };
  const Quat qb{f(qb0.w), f(qb0.x), f(qb0.y), f(qb0.z)};
  const V beta = K(1.0) - alpha;
  const Quat q{qa.w * beta + qb.w * alpha, qa.x * beta + qb.x * alpha, qa.y * beta + qb.y * alpha,
               qa.z * beta + qb.z * alpha};
  const V n = hn::Sqrt(dot(q, q));
  const M positive = n > hn::Zero(D());
  auto g = [&](const V& c, const V& fallback) { return hn::IfThenElse(positive, c / n, fallback); };
  return {g(q.w, qa.w), g(q.x, qa.x), g(q.y, qa.y), g(q.z, qa.z)};
}
HWY_INLINE Arms nlerp(const Arms& a, const Arms& b, const V& alpha) {
  return {nlerp(a.arm1, b.arm1, alpha), nlerp(a.arm2, b.arm2, alpha)};
}
HWY_INLINE Arms pick(const M& m, const Arms& a, const Arms& b) {
  auto q = [&](const Quat& x, const Quat& y) {
    return Quat{hn::IfThenElse(m, x.w, y.w), hn::IfThenElse(m, x.x, y.x),
                hn::IfThenElse(m, x.y, y.y), hn::IfThenElse(m, x.z, y.z)};
  };
  return {q(a.arm1, b.arm1), q(a.arm2, b.arm2)};
}
HWY_INLINE Angles pick(const M& m, const Angles& a, const Angles& b) {
  return {hn::IfThenElse(m, a.arm1_flap, b.arm1_flap), hn::IfThenElse(m, a.arm2_flap, b.arm2_flap),
          hn::IfThenElse(m, a.arm1_sweep, b.arm1_sweep),
          hn::IfThenElse(m, a.arm2_sweep, b.arm2_sweep)};
}
// wingbeat.cpp's decompose_joint: the span axis q·(1, 0, 0), as glm rotates it.
HWY_INLINE void decompose_joint(const Quat& q, V& flap, V& sweep) {
  const V zero = hn::Zero(D()), one = K(1.0);
  const Vec3 d = rotate(q, {one, zero, zero});
  flap = asin(clamp(d.y, K(-1.0), one));
  sweep = atan2(d.z, d.x);
}

// One lane's inputs before the trigonometry, from its BatchFlight and the
// route, each by the helper pose() itself calls (or its formula on the
// record's copy), so that a change there reaches both.
struct PoseInputs {
  // The route sample's u; its position and direction are the SIMD lanes',
  // from the segment's control points at its local t, the distance flown and
  // a bound's arc offset.
  double u = 0;
  const glm::dvec3* segment = nullptr;
  double segment_t = 0, distance = 0, arc = 0;
  double bank = 0;
  double running = 0;                               // the running phase (reduced in the lanes)
  Mode target = Mode::Level, source = Mode::Level;  // source: the blend's from-mode
  bool blending = false;
  double alpha = 1;
  // A blend from a blend: the source itself blends from `source2` at
  // `source_alpha` (blended_joints' first level of recursion).
  bool nested = false;
  Mode source2 = Mode::Level;
  double source_alpha = 1;
  double amplitude = 1;
  double hold = 0;  // the held pose's weight (glide_weight)
  Style style = Style::Flap;
  bool limited = false;  // limited_at (a steep climb sends the lane to pose())
};

// Whether `time` lies in one of `spans` (flight.h's limited_at).
bool in_spans(std::span<const std::pair<double, double>> spans, double time) {
  for (const auto& [from, to] : spans)
    if (time >= from && time <= to) return true;
  return false;
}

// The blend timeline's event and α (mode_choice.h); false where the lane is
// pose()'s: a blend from a blend from a blend (blended_joints' recursion past
// its first level), the keyframe baseline's keys.
HWY_INLINE bool lane_events(const BatchFlight& b, double time, PoseInputs& in) {
  if (b.scalar) return false;
  const int e = event_in(b.events, b.timeline_lead, time * b.timeline_scale, in.alpha);
  in.blending = e > 0 && in.alpha < 1;
  in.target = b.events[e].target;
  in.source = in.blending ? b.events[e - 1].target : in.target;
  // blended_joints' condition for blending the source too.
  in.nested = in.blending && e - 1 != 0 && b.events[e].source_alpha < 1;
  if (in.nested) {
    if (e - 2 != 0 && b.events[e - 1].source_alpha < 1) return false;
    in.source2 = b.events[e - 2].target;
    in.source_alpha = b.events[e].source_alpha;
    if (in.source2 == Mode::Keyframe) return false;
  }
  return in.target != Mode::Keyframe && in.source != Mode::Keyframe;
}

// sample_at_distance's u (timing.h), and the segment holding it, whose
// lines are asked for now: the lanes read them after the tables.
HWY_INLINE void lane_route(const BatchFlight& b, double time, PoseInputs& in) {
  in.distance = b.speed * time;
  const Route& route = b.flight->route;
  in.u = route.u_at_distance(in.distance);
  in.segment = route.segment_at(in.u, in.segment_t);
  __builtin_prefetch(in.segment);
  __builtin_prefetch(in.segment + 3);
}

// pose()'s time tables for a lane on a route without take-off or landing
// (whose amplitude factor and slowness are then 1 and 0): bank_at,
// running_phase, power_amplitude, glide_weight, arc_offset, limited_at.
HWY_INLINE void lane_tables(const BatchFlight& b, double time, PoseInputs& in) {
  if (!b.arcs.empty()) in.arc = arc_offset(b.arcs, time);
  in.bank = sampled_at(b.bank, b.bank_t0, b.bank_step, time);
  in.running = b.phase.empty() ? b.phase_rate * time + b.phase_base
                               : table_phase(b.phase, b.phase_t0, b.phase_step, time);
  in.amplitude =
      b.amplitude * (b.power.empty() ? 1.0 : sampled_at(b.power, b.bank_t0, b.bank_step, time));
  if (!b.glides.empty()) {
    bool gliding = false;
    in.hold = glide_weight(b.glides, time, gliding);
    if (gliding) in.style = b.hold_style;
  }
  in.limited = !b.limited_spans.empty() && in_spans(b.limited_spans, time);
}

// The line of `table` that sampled_at reads at `time`, asked for ahead.
HWY_INLINE void prefetch_sample(std::span<const double> table, double t0, double step,
                                double time) {
  if (table.size() < 2) return;
  const double x = std::clamp((time - t0) / step, 0.0, static_cast<double>(table.size() - 2));
  const double* at = table.data() + static_cast<size_t>(x);
  __builtin_prefetch(at);
  // at[1] is on the next line only where at[0] ends one.
  if ((reinterpret_cast<std::uintptr_t>(at + 1) & 63) == 0) __builtin_prefetch(at + 1);
}
// Every line a lane at `time` will read of its flight, but for the route's
// inverse cell and segment (whose addresses the route keeps to itself).
HWY_INLINE void prefetch_lane(const BatchFlight& b, double time) {
  if (b.scalar) return;
  const char* route = reinterpret_cast<const char*>(&b.flight->route);
  // What u_at_distance and segment_at read of it: its first 64 bytes.
  __builtin_prefetch(route);
  __builtin_prefetch(route + 63);
  prefetch_sample(b.bank, b.bank_t0, b.bank_step, time);
  prefetch_sample(b.power, b.bank_t0, b.bank_step, time);
  prefetch_sample(b.phase, b.phase_t0, b.phase_step, time);
  __builtin_prefetch(b.events.data());
  if (!b.glides.empty()) __builtin_prefetch(b.glides.data());
  if (!b.arcs.empty()) __builtin_prefetch(b.arcs.data());
}

// The line of the route's inverse cell that u_at_distance reads first (the
// cell's last coefficient, its split flag), asked for ahead.
HWY_INLINE void prefetch_inverse(const BatchFlight& b, double time) {
  if (b.scalar) return;
  const char* cell = static_cast<const char*>(b.flight->route.inverse_cell_address(b.speed * time));
  __builtin_prefetch(cell + 40);
}

// One chunk's inputs (the lanes' PoseInputs and their flights' constants),
// a column per value.
struct InputColumns {
  Column segment[4][3], t, distance, length, derivative_scale, arc, has_arc;
  Column bank, running, alpha, amplitude, hold, glide_flap;
  Column max_climb, slowness, target, source, blending, bound, nested, source2, source_alpha;
  Column head[3], tail[3], left_shoulder[3], right_shoulder[3];
  Column left_wrist, right_wrist, arm2, stroke_w, stroke_z;
};

void set3(Column (&c)[3], size_t i, const glm::dvec3& v) {
  c[0].v[i] = v.x, c[1].v[i] = v.y, c[2].v[i] = v.z;
}

double mode_code(Mode m) {
  return m == Mode::Ascent ? 1.0 : m == Mode::Descent ? 2.0 : 0.0;
}

// A straight stand-in segment for pose()'s lanes: any finite values will do.
const glm::dvec3 kStandIn[4] = {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {0, 0, 3}};

void fill_lane(InputColumns& c, size_t i, const PoseInputs& in, const BatchFlight& b) {
  const glm::dvec3* s = in.segment ? in.segment : kStandIn;
  for (int k = 0; k < 4; ++k) set3(c.segment[k], i, s[k]);
  c.t.v[i] = in.segment_t, c.distance.v[i] = in.distance, c.length.v[i] = b.length;
  c.derivative_scale.v[i] = b.derivative_scale;
  c.arc.v[i] = in.arc, c.has_arc.v[i] = b.arcs.empty() ? 0.0 : 1.0;
  c.bank.v[i] = in.bank, c.running.v[i] = in.running, c.alpha.v[i] = in.alpha;
  c.amplitude.v[i] = in.amplitude, c.hold.v[i] = in.hold, c.glide_flap.v[i] = b.glide_arm1_flap;
  c.max_climb.v[i] = b.max_climb, c.slowness.v[i] = b.slowness;
  c.target.v[i] = mode_code(in.target), c.source.v[i] = mode_code(in.source);
  c.blending.v[i] = in.blending ? 1.0 : 0.0, c.bound.v[i] = b.bound ? 1.0 : 0.0;
  c.nested.v[i] = in.nested ? 1.0 : 0.0, c.source2.v[i] = mode_code(in.source2);
  c.source_alpha.v[i] = in.source_alpha;
  set3(c.head, i, b.head), set3(c.tail, i, b.tail);
  set3(c.left_shoulder, i, b.left_shoulder), set3(c.right_shoulder, i, b.right_shoulder);
  c.left_wrist.v[i] = b.left_wrist_x, c.right_wrist.v[i] = b.right_wrist_x;
  c.arm2.v[i] = b.arm2_length, c.stroke_w.v[i] = b.stroke_w, c.stroke_z.v[i] = b.stroke_z;
}

HWY_INLINE Vec3 load3(const Column& x, const Column& y, const Column& z) {
  return {load(x), load(y), load(z)};
}
HWY_INLINE Vec3 load3(const Column (&c)[3]) {
  return load3(c[0], c[1], c[2]);
}
HWY_INLINE M flag(const Column& c) {
  return load(c) != hn::Zero(D());
}

// flight.cpp's wing_at, apply_glide and apply_held: the event's angles,
// blended from the previous event's while α < 1, then the held pose
// blended over them by the hold weight; `shown` gets the record's angles.
HWY_INLINE void wing_pose(const InputColumns& c, const V& phi, const V& sin_phi, Arms& joints,
                          Angles& shown) {
  const ModeAngles m = mode_angles(phi, sin_phi);
  const V amplitude = load(c.amplitude);
  const Angles target = pick_mode(m, load(c.target), amplitude);
  joints = joints_of(target);
  shown = target;
  const M blending = flag(c.blending);
  const V hold = load(c.hold);
  const M holding = hold > hn::Zero(D());
  if (hn::AllFalse(D(), hn::Or(blending, holding))) return;
  if (!hn::AllFalse(D(), blending)) {
    Arms source = joints_of(pick_mode(m, load(c.source), amplitude));
    // blended_joints' recursion, one level: the source blended from its own.
    const M nested = flag(c.nested);
    if (!hn::AllFalse(D(), nested)) {
      const Arms source2 = joints_of(pick_mode(m, load(c.source2), amplitude));
      source = pick(nested, nlerp(source2, source, load(c.source_alpha)), source);
    }
    joints = pick(blending, nlerp(source, joints, load(c.alpha)), joints);
  }
  const M held_fully = hn::And(holding, hold >= K(1.0));
  Angles held{};
  if (!hn::AllFalse(D(), holding)) {
    const Angles glide{load(c.glide_flap), hn::Zero(D()), m.descent.arm1_sweep,
                       m.descent.arm2_sweep};
    const Angles fold{K(kFoldArm1Flap), K(kFoldArm2Flap), K(kFoldArm1Sweep), K(kFoldArm2Sweep)};
    held = pick(flag(c.bound), fold, glide);
    const Arms held_joints = joints_of(held);
    joints = pick(holding, pick(held_fully, held_joints, nlerp(joints, held_joints, hold)), joints);
  }
  Angles decomposed;
  decompose_joint(joints.arm1, decomposed.arm1_flap, decomposed.arm1_sweep);
  decompose_joint(joints.arm2, decomposed.arm2_flap, decomposed.arm2_sweep);
  shown = pick(held_fully, held, pick(hn::Or(blending, holding), decomposed, target));
}

// The batch's results, a column per value.
struct Results {
  Column rotation[kPartCount][4], position[kPartCount][3], tip_left[3], tip_right[3];
  Column heading, climb, tail_pitch, tail_spread, wing[4];
  Column route_position[3], phase;
  Column off;  // 1: a vertical or degenerate direction or too steep a climb: pose()'s lane
};

HWY_INLINE void put(const Quat& q, const Vec3& p, Results& r, Part part) {
  Column* rot = r.rotation[index(part)];
  store(q.w, rot[0]), store(q.x, rot[1]), store(q.y, rot[2]), store(q.z, rot[3]);
  Column* at = r.position[index(part)];
  store(p.x, at[0]), store(p.y, at[1]), store(p.z, at[2]);
}
HWY_INLINE void put3(const Vec3& p, Column (&c)[3]) {
  store(p.x, c[0]), store(p.y, c[1]), store(p.z, c[2]);
}

// flight.cpp's forward_kinematics: Body → Head, Tail, Arm1 → Arm2, the tips.
HWY_INLINE void forward_kinematics(const InputColumns& c, const Quat& body, const Vec3& origin,
                                   const Arms& joints, Results& r) {
  const Quat arm1_left = z_rotation_times(load(c.stroke_w), load(c.stroke_z), joints.arm1);
  put(body, origin, r, Part::Body);
  put(body, add(rotate(body, load3(c.head)), origin), r, Part::Head);
  put(body, add(rotate(body, load3(c.tail)), origin), r, Part::Tail);
  const Quat left1 = mul(body, arm1_left);
  const Vec3 left1_at = add(rotate(body, load3(c.left_shoulder)), origin);
  const Quat left2 = mul(left1, joints.arm2);
  const Vec3 left2_at = add(rotate_x_axis(left1, load(c.left_wrist)), left1_at);
  const Quat right1 = mul(body, mirror(arm1_left));
  const Vec3 right1_at = add(rotate(body, load3(c.right_shoulder)), origin);
  const Quat right2 = mul(right1, mirror(joints.arm2));
  const Vec3 right2_at = add(rotate_x_axis(right1, load(c.right_wrist)), right1_at);
  put(left1, left1_at, r, Part::LeftArm1);
  put(left2, left2_at, r, Part::LeftArm2);
  put(right1, right1_at, r, Part::RightArm1);
  put(right2, right2_at, r, Part::RightArm2);
  const V arm2 = load(c.arm2);
  put3(add(rotate_x_axis(left2, arm2), left2_at), r.tip_left);
  put3(add(rotate_x_axis(right2, hn::Neg(arm2)), right2_at), r.tip_right);
}

// head_tail.cpp's head_and_tail for a bird on a route without take-off or
// landing (no pitch-up, no flare): the head's and the tail's rotations
// replace the body's at their pivots.
HWY_INLINE void head_and_tail(const V& heading, const V& climb, const V& bank, const V& slowness,
                              const Quat& body, Results& r) {
  const V yaw = clamp(K(-kHeadYaw) * bank, K(-kHeadYawMax), K(kHeadYawMax));
  const V body_pitch = climb + hn::Zero(D());
  const V neck = clamp(body_pitch - K(kHeadPitch) * climb, K(-kNeckPitch), K(kNeckPitch));
  const Quat head = body_rotation(heading + yaw, body_pitch - neck, K(kHeadRoll) * bank);
  const V tail_pitch = clamp(K(-kTailClimb) * climb, K(-kTailClimbMax), K(kTailClimbMax));
  const V tail_twist = clamp(K(kTailTwist) * bank, K(-kTailTwistMax), K(kTailTwistMax));
  const V spread =
      K(kTailSpreadMax) * clamp(max_of(slowness, hn::Zero(D())), hn::Zero(D()), K(1.0));
  const Quat tail =
      mul(body, mul(axis_rotation(tail_pitch, 1, 0, 0), axis_rotation(tail_twist, 0, 0, 1)));
  Column* h = r.rotation[index(Part::Head)];
  store(head.w, h[0]), store(head.x, h[1]), store(head.y, h[2]), store(head.z, h[3]);
  Column* t = r.rotation[index(Part::Tail)];
  store(tail.w, t[0]), store(tail.x, t[1]), store(tail.y, t[2]), store(tail.z, t[3]);
  store(tail_pitch, r.tail_pitch);
  store(spread, r.tail_spread);
}

// timing.h's sample_at_arc after u: Route::position_and_derivative on the
// segment (eqs. 4.6, 4.7), the unit tangent, straight on past either end,
// a bound's arc; `off` where the tangent vanishes (travel_direction's
// differences) or the travel is vertical (a borrowed heading).
HWY_INLINE void route_sample(const InputColumns& c, Vec3& position, Vec3& direction, V& horizontal,
                             M& off) {
  const V t = load(c.t), m = K(1.0) - t, three = K(3.0), two = K(2.0);
  const Vec3 b0 = load3(c.segment[0]), b1 = load3(c.segment[1]), b2 = load3(c.segment[2]),
             b3 = load3(c.segment[3]);
  auto point = [&](const V& p0, const V& p1, const V& p2, const V& p3) {
    return m * m * m * p0 + three * t * m * m * p1 + three * t * t * m * p2 + t * t * t * p3;
  };
  const V scale = load(c.derivative_scale);
  auto tangent = [&](const V& p0, const V& p1, const V& p2, const V& p3) {
    return scale * (m * m * (p1 - p0) + two * t * m * (p2 - p1) + t * t * (p3 - p2));
  };
  const Vec3 d{tangent(b0.x, b1.x, b2.x, b3.x), tangent(b0.y, b1.y, b2.y, b3.y),
               tangent(b0.z, b1.z, b2.z, b3.z)};
  const V n = hn::Sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  direction = {d.x / n, d.y / n, d.z / n};
  const V s = load(c.distance), zero = hn::Zero(D());
  const V beyond = s - load(c.length);
  const V past = hn::IfThenElse(s < zero, s, hn::IfThenElse(zero < beyond, beyond, zero));
  position = {point(b0.x, b1.x, b2.x, b3.x) + direction.x * past,
              point(b0.y, b1.y, b2.y, b3.y) + direction.y * past,
              point(b0.z, b1.z, b2.z, b3.z) + direction.z * past};
  position.y = hn::IfThenElse(flag(c.has_arc), position.y + load(c.arc), position.y);
  horizontal = hn::Sqrt(direction.x * direction.x + direction.z * direction.z);
  off = hn::Or(hn::Not(n > K(1e-9)), hn::Not(horizontal > K(1e-9)));
}

// phase.h's reduced_phase: the running phase to [0, 2π), by the same steps.
HWY_INLINE V reduced_phase(const V& running) {
  const V two_pi = K(2 * kPi);
  const V phase = running - two_pi * hn::Floor(running / two_pi);
  const V below = hn::IfThenElse(phase >= two_pi, phase - two_pi, phase);
  return hn::IfThenElse(below < hn::Zero(D()), below + two_pi, below);
}

// pose() for a chunk of lanes, from the route sample on.
void pose_columns(const InputColumns& c, Results& r) {
  Vec3 position, direction;
  V horizontal;
  M off;
  route_sample(c, position, direction, horizontal, off);
  put3(position, r.route_position);
  const V bank = load(c.bank);
  const V heading = atan2(direction.x, direction.z);
  const V climb = atan2(direction.y, horizontal);
  store(hn::IfThenElseZero(hn::Or(off, climb > load(c.max_climb)), K(1.0)), r.off);
  const V phi = reduced_phase(load(c.running));
  store(phi, r.phase);
  V sin_phi, cos_phi;
  sincos(phi, sin_phi, cos_phi);
  Arms joints;
  Angles shown;
  wing_pose(c, phi, sin_phi, joints, shown);
  const Quat body = body_rotation(direction, horizontal, bank);
  forward_kinematics(c, body, position, joints, r);
  head_and_tail(heading, climb, bank, load(c.slowness), body, r);
  store(heading, r.heading), store(climb, r.climb);
  store(shown.arm1_flap, r.wing[0]), store(shown.arm2_flap, r.wing[1]);
  store(shown.arm1_sweep, r.wing[2]), store(shown.arm2_sweep, r.wing[3]);
}

// Lane i of the results as pose() returns it.
void write_lane(const Results& r, size_t i, const PoseInputs& in, double time, double speed,
                Pose& out) {
  BirdState& s = out.state;
  s = BirdState{
      .time = time,
      .u = in.u,
      .position = {r.route_position[0].v[i], r.route_position[1].v[i], r.route_position[2].v[i]},
      .speed = speed,
      .heading = r.heading.v[i],
      .climb = r.climb.v[i],
      .bank = in.bank,
      .mode = in.target,
      .from_mode = in.blending ? std::optional<Mode>(in.source) : std::nullopt,
      .alpha = in.blending ? in.alpha : 0.0,
      .phase = r.phase.v[i],
      .left_wing = {r.wing[0].v[i], r.wing[1].v[i], r.wing[2].v[i], r.wing[3].v[i]},
      .amplitude = in.amplitude,
      .style = in.style,
      .tail_pitch = r.tail_pitch.v[i],
      .tail_spread = r.tail_spread.v[i],
      .limited = in.limited};
  for (int p = 0; p < kPartCount; ++p) {
    const Column* q = r.rotation[p];
    const Column* t = r.position[p];
    out.part_to_world[p] = {glm::dquat(q[0].v[i], q[1].v[i], q[2].v[i], q[3].v[i]),
                            glm::dvec3(t[0].v[i], t[1].v[i], t[2].v[i])};
  }
  out.tip_left = {r.tip_left[0].v[i], r.tip_left[1].v[i], r.tip_left[2].v[i]};
  out.tip_right = {r.tip_right[0].v[i], r.tip_right[1].v[i], r.tip_right[2].v[i]};
}

// Whether lane `b` at `time` starts in the SIMD lanes (PoseBatch::in_lanes).
bool simd_lane(const BatchFlight& b, double time) {
  PoseInputs in;
  return lane_events(b, time, in);
}

// How many lanes ahead a lane's lines are asked for: a lane takes some
// 100 ns, a line from memory about as long.
constexpr size_t kAhead = 16;

}  // namespace

bool lane_in_simd(const BatchFlight& b, double time) {
  return simd_lane(b, time);
}

// Lane i = flights[which ? which[i] : i] at times[i] (or at `time` where
// times is null).
void pose_lanes(const BatchFlight* flights, const std::uint32_t* which, const double* times,
                double time, Pose* out, size_t n) {
  const size_t lanes = hn::Lanes(D());
  auto flight_of = [&](size_t k) -> const BatchFlight& { return flights[which ? which[k] : k]; };
  auto time_of = [&](size_t k) { return times ? times[k] : time; };
  InputColumns c;
  Results r;
  PoseInputs in[kMaxLanes];
  bool simd[kMaxLanes];
  for (size_t start = 0; start < n; start += lanes) {
    const size_t count = std::min(lanes, n - start);
    for (size_t k = start + kAhead; k < std::min(n, start + kAhead + count); ++k)
      prefetch_lane(flight_of(k), time_of(k));
    // The route's inverse cell, from the route whose line was asked for
    // kAhead lanes ago.
    for (size_t k = start + kAhead / 2; k < std::min(n, start + kAhead / 2 + count); ++k)
      prefetch_inverse(flight_of(k), time_of(k));
    // The route first, lane after lane, so that their inverse cells are
    // fetched side by side; then the tables, while the segments arrive.
    bool any = false;
    for (size_t i = 0; i < count; ++i) {
      // What lane_route and lane_tables set only on some paths (a whole
      // PoseInputs{} here would be stored in pieces and read back whole).
      in[i].segment = nullptr, in[i].arc = 0, in[i].hold = 0, in[i].style = Style::Flap;
      in[i].source2 = Mode::Level, in[i].source_alpha = 1;
      simd[i] = lane_events(flight_of(start + i), time_of(start + i), in[i]);
      if (simd[i]) lane_route(flight_of(start + i), time_of(start + i), in[i]);
      any = any || simd[i];
    }
    if (!any) {
      for (size_t i = 0; i < count; ++i)
        out[start + i] = pose(*flight_of(start + i).flight, time_of(start + i));
      continue;
    }
    for (size_t i = 0; i < lanes; ++i) {
      // Lanes past the end repeat the last one and are not written.
      const size_t j = std::min(i, count - 1);
      if (i < count && simd[i]) lane_tables(flight_of(start + i), time_of(start + i), in[i]);
      fill_lane(c, i, i < count ? in[i] : in[j], flight_of(start + j));
    }
    pose_columns(c, r);
    for (size_t i = 0; i < count; ++i) {
      const BatchFlight& b = flight_of(start + i);
      const double t = time_of(start + i);
      if (!simd[i] || r.off.v[i] != 0) {
        out[start + i] = pose(*b.flight, t);
      } else {
        write_lane(r, i, in[i], t, b.speed, out[start + i]);
      }
    }
  }
}

}  // namespace wingbeat::motion::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace wingbeat::motion {

HWY_EXPORT(pose_lanes);
HWY_EXPORT(lane_in_simd);

BatchFlight batch_flight(const Flight& f) {
  BatchFlight b;
  const PoseConstants& h = f.hot;
  b.flight = &f;
  // pose_lanes' lanes: natural flights on a route without take-off or landing.
  b.scalar = h.model != Model::Natural || h.in_place || f.ends.active();
  b.bound = f.hold_style == Style::Bound;
  b.hold_style = f.hold_style;
  b.speed = h.speed_mps;
  b.length = f.route.length();
  b.derivative_scale = 3.0 * f.route.segment_count();
  b.amplitude = h.amplitude;
  b.max_climb = f.climb_spans.empty() ? std::numeric_limits<double>::infinity()
                                      : f.desc.species.max_climb_rad;
  // pose()'s max(max(0, 1 − v/U), the ends' slowness), the latter 0 here.
  b.slowness = std::max(std::max(0.0, 1 - h.speed_mps / f.desc.species.cruise_mps), 0.0);
  b.glide_arm1_flap = f.glide_arm1_flap;
  b.bank = f.bank_table, b.power = f.power_table, b.phase = f.phase_table;
  b.bank_t0 = f.bank_t0, b.bank_step = f.bank_step;
  b.phase_t0 = f.phase_t0, b.phase_step = f.phase_step;
  b.phase_rate = h.phase_rate, b.phase_base = h.phase_base;
  b.timeline_scale = h.timeline_scale, b.timeline_lead = h.timeline_lead;
  b.events = f.events, b.glides = f.glides, b.arcs = f.arcs, b.limited_spans = f.limited_spans;
  b.head = h.head, b.tail = h.tail, b.left_shoulder = h.left_shoulder;
  b.right_shoulder = h.right_shoulder;
  b.left_wrist_x = h.left_wrist_x, b.right_wrist_x = h.right_wrist_x;
  b.arm2_length = h.arm2_length, b.stroke_w = h.stroke_w, b.stroke_z = h.stroke_z;
  return b;
}

PoseBatch::PoseBatch(std::span<const Flight> flights) {
  flights_.reserve(flights.size());
  for (const Flight& f : flights) flights_.push_back(batch_flight(f));
}

PoseBatch::PoseBatch(std::span<const Flight* const> flights) {
  flights_.reserve(flights.size());
  for (const Flight* f : flights) flights_.push_back(batch_flight(*f));
}

void PoseBatch::pose_all(double time, std::span<Pose> out) const {
  HWY_DYNAMIC_DISPATCH(pose_lanes)
  (flights_.data(), nullptr, nullptr, time, out.data(), std::min(flights_.size(), out.size()));
}

void PoseBatch::pose(std::span<const std::uint32_t> which, std::span<const double> times,
                     std::span<Pose> out) const {
  HWY_DYNAMIC_DISPATCH(pose_lanes)
  (flights_.data(), which.data(), times.data(), 0.0, out.data(),
   std::min({which.size(), times.size(), out.size()}));
}

bool PoseBatch::in_lanes(std::size_t i, double time) const {
  return HWY_DYNAMIC_DISPATCH(lane_in_simd)(flights_[i], time);
}

void pose_batch(std::span<const Flight* const> flights, std::span<const double> times,
                std::span<Pose> out) {
  // One record per run of lanes of one flight (World::update asks each
  // bird at its shutter steps in a row), not one per lane.
  std::vector<const Flight*> distinct;
  std::vector<std::uint32_t> which(std::min({flights.size(), times.size(), out.size()}));
  for (std::size_t i = 0; i < which.size(); ++i) {
    if (distinct.empty() || distinct.back() != flights[i]) distinct.push_back(flights[i]);
    which[i] = static_cast<std::uint32_t>(distinct.size() - 1);
  }
  const PoseBatch batch(distinct);
  batch.pose(which, times, out);
}

const char* pose_batch_target() {
  // The best target compiled here that this CPU has: the lowest bit set.
  // None of them: the baseline's, which is always compiled.
  const std::int64_t targets = hwy::SupportedTargets() & HWY_TARGETS;
  return hwy::TargetName(targets ? targets & -targets : HWY_STATIC_TARGET);
}

}  // namespace wingbeat::motion
#endif
