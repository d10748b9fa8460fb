#include "geometry/plumage.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

namespace wingbeat::geometry {
namespace {

using glm::vec3;

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}
vec3 mix(const vec3& a, const vec3& b, float t) {
  return a + (b - a) * t;
}
// 1 on the upper side, 0 underneath, blended over the edges.
float upper(const vec3& n) {
  return smoothstep(-0.35f, 0.35f, n.y);
}
// 1 inside [a, b] with soft edges of width e.
float band(float x, float a, float b, float e) {
  return smoothstep(a - e, a, x) * (1 - smoothstep(b, b + e, x));
}
float wave(float x) {
  return 0.5f + 0.5f * std::sin(2 * std::numbers::pi_v<float> * x);
}

// Where a wing vertex lies: span fraction over the whole wing, chord fraction,
// and fraction of the hand wing (< 0 on the arm wing).
struct WingPoint {
  float eta, xi, hand;
  bool finger;
};

struct Context {
  float wrist_eta;  // the wrist's span fraction
  BodyShape body;
  HeadShape head;
  WingPoint wing(const SurfacePoint& s) const {
    return {s.uv.x, s.uv.y, (s.uv.x - wrist_eta) / (1 - wrist_eta), s.surface > 0};
  }
  float eye(const vec3& p) const {  // 1 on the eye, either side
    const vec3 q(std::abs(p.x), p.y, p.z);
    return 1 - smoothstep(0.16f * head.radius, 0.26f * head.radius, glm::distance(q, head.eye));
  }
  // 0 at the body's tail end … 1 at its front.
  float along(const vec3& p) const { return (p.z - body.z_back) / (body.z_front - body.z_back); }
};

// --- gull: white, pale grey mantle and upper wings, black wingtips, yellow bill
BirdPlumage gull(const Context& c) {
  const vec3 white(0.80f, 0.80f, 0.78f), grey(0.50f, 0.53f, 0.57f), black(0.03f, 0.03f, 0.035f);
  const vec3 yellow(0.80f, 0.55f, 0.05f), red(0.55f, 0.06f, 0.03f);
  BirdPlumage p;
  p.body = [=](const vec3& x, const vec3& n, const SurfacePoint&) {
    const float mantle = band(c.along(x), 0.3f, 0.85f, 0.1f) * smoothstep(0.4f, 0.8f, n.y);
    return mix(white, grey, mantle);
  };
  p.head = [=](const vec3& x, const vec3& n, const SurfacePoint& s) {
    if (s.surface == 1) {  // the red gonys spot on the lower mandible
      return mix(yellow, red, band(s.uv.x, 0.62f, 0.8f, 0.06f) * (1 - upper(n)));
    }
    return mix(white, vec3(0.12f, 0.1f, 0.04f), c.eye(x));
  };
  p.tail = [=](const vec3&, const vec3&, const SurfacePoint&) { return white; };
  p.arm1 = [=](const vec3&, const vec3& n, const SurfacePoint& s) {
    const WingPoint w = c.wing(s);
    const vec3 top = mix(grey, white, smoothstep(0.8f, 0.95f, w.xi));  // white trailing edge
    return mix(white, top, upper(n));
  };
  p.arm2 = [=](const vec3&, const vec3& n, const SurfacePoint& s) {
    const WingPoint w = c.wing(s);
    // The white trailing edge runs on along the inner primaries.
    const float trailing = smoothstep(0.8f, 0.95f, w.xi) * (1 - smoothstep(0.3f, 0.6f, w.hand));
    const vec3 base = mix(white, mix(grey, white, trailing), upper(n));
    return mix(base, black, smoothstep(0.6f, 0.76f, w.hand));  // black on both sides
  };
  return p;
}

// --- albatross: white body and head, dark upper wings and back, white
// underwing with dark margins, dark bill
BirdPlumage albatross(const Context& c) {
  const vec3 white(0.80f, 0.80f, 0.78f), dark(0.045f, 0.038f, 0.032f);
  const vec3 bill(0.12f, 0.1f, 0.09f);
  BirdPlumage p;
  p.body = [=](const vec3& x, const vec3& n, const SurfacePoint&) {
    const float back = band(c.along(x), 0.3f, 0.8f, 0.1f) * smoothstep(0.45f, 0.8f, n.y);
    return mix(white, dark, back);
  };
  p.head = [=](const vec3& x, const vec3&, const SurfacePoint& s) {
    if (s.surface == 1) return bill;
    return mix(white, vec3(0.1f, 0.09f, 0.08f), std::min(1.0f, 1.3f * c.eye(x)));
  };
  p.tail = [=](const vec3&, const vec3& n, const SurfacePoint& s) {
    return mix(white, vec3(0.08f, 0.07f, 0.065f), smoothstep(0.45f, 0.75f, s.uv.x) * upper(n));
  };
  auto wing = [=](const vec3&, const vec3& n, const SurfacePoint& s) {
    const WingPoint w = c.wing(s);
    const float inner = band(w.xi, 0.18f, 0.72f, 0.12f) * (1 - smoothstep(0.55f, 0.85f, w.eta));
    const vec3 under = mix(dark, white, inner);
    return mix(under, dark, upper(n));
  };
  p.arm1 = wing;
  p.arm2 = wing;
  return p;
}

// --- buzzard: browns, mottled upper wing, pale underwing with dark carpal
// patch, dark trailing edge and dark finger tips, barred tail
BirdPlumage buzzard(const Context& c) {
  const vec3 dark(0.09f, 0.055f, 0.032f), mid(0.19f, 0.115f, 0.065f);
  const vec3 pale(0.52f, 0.43f, 0.32f), black(0.045f, 0.035f, 0.028f);
  BirdPlumage p;
  p.body = [=](const vec3& x, const vec3& n, const SurfacePoint& s) {
    const float t = c.along(x);
    const vec3 back = mix(dark, mid, 0.3f * wave(3 * t));
    // Streaked brown underparts with the pale breast band.
    vec3 under = mix(mid, dark, 0.5f * smoothstep(0.6f, 0.9f, wave(6 * s.uv.y)));
    under = mix(under, pale, band(t, 0.45f, 0.62f, 0.06f));
    return mix(under, back, upper(n));
  };
  p.head = [=](const vec3& x, const vec3&, const SurfacePoint& s) {
    if (s.surface == 1) {  // dark hooked bill, yellow cere at its base
      return mix(vec3(0.62f, 0.5f, 0.08f), vec3(0.05f, 0.05f, 0.055f),
                 smoothstep(0.12f, 0.28f, s.uv.x));
    }
    return mix(vec3(0.15f, 0.095f, 0.055f), vec3(0.035f, 0.025f, 0.022f), c.eye(x));
  };
  p.tail = [=](const vec3&, const vec3& n, const SurfacePoint& s) {
    const float bars = smoothstep(0.55f, 0.85f, wave(5 * s.uv.x + 0.25f));
    const vec3 top = mix(mid, dark, 0.7f * bars);
    const vec3 under = mix(pale, mid, 0.6f * bars);
    return mix(under, top, upper(n));
  };
  auto wing = [=](const vec3&, const vec3& n, const SurfacePoint& s) {
    const WingPoint w = c.wing(s);
    // Mottled bands across the upper wing: coverts lighter than flight feathers.
    const vec3 top = mix(dark, mid, 0.65f * band(w.xi, 0.15f, 0.5f, 0.1f) * wave(4 * w.eta));
    vec3 under = pale;
    under = mix(under, dark,
                band(w.eta, c.wrist_eta - 0.06f, c.wrist_eta + 0.06f, 0.05f) *
                    (1 - smoothstep(0.3f, 0.45f, w.xi)));    // carpal patch
    under = mix(under, mid, smoothstep(0.8f, 0.95f, w.xi));  // dark trailing edge
    vec3 col = mix(under, top, upper(n));
    if (w.finger) col = mix(col, black, smoothstep(0.82f, 0.95f, w.eta));
    return col;
  };
  p.arm1 = wing;
  p.arm2 = wing;
  return p;
}

// --- pigeon: blue-grey, dark bill, two black wing bars, darker primaries,
// dark tail band
BirdPlumage pigeon(const Context& c) {
  const vec3 body(0.28f, 0.31f, 0.36f), wing(0.40f, 0.43f, 0.48f), bar(0.04f, 0.04f, 0.05f);
  const vec3 primaries(0.12f, 0.13f, 0.15f), under(0.58f, 0.6f, 0.64f);
  BirdPlumage p;
  p.body = [=](const vec3& x, const vec3& n, const SurfacePoint&) {
    const float rump = band(c.along(x), 0.05f, 0.3f, 0.08f) * upper(n);  // pale rump
    return mix(mix(body, wing, 0.4f * upper(n)), under, 0.6f * rump);
  };
  p.head = [=](const vec3& x, const vec3&, const SurfacePoint& s) {
    if (s.surface == 1) {  // dark bill, whitish cere
      return mix(vec3(0.62f, 0.62f, 0.6f), vec3(0.07f, 0.06f, 0.06f),
                 smoothstep(0.15f, 0.3f, s.uv.x));
    }
    // Iridescent green-purple neck below the slate head.
    const float neck = 1 - smoothstep(c.head.centre.z - 1.5f * c.head.radius, c.head.centre.z, x.z);
    const vec3 col = mix(vec3(0.2f, 0.22f, 0.27f), vec3(0.12f, 0.24f, 0.17f), neck);
    return mix(col, vec3(0.4f, 0.12f, 0.04f), c.eye(x));  // orange eye
  };
  p.tail = [=](const vec3&, const vec3& n, const SurfacePoint& s) {
    return mix(mix(under, body, upper(n)), bar, smoothstep(0.72f, 0.82f, s.uv.x));
  };
  p.arm1 = [=](const vec3&, const vec3& n, const SurfacePoint& s) {
    const WingPoint w = c.wing(s);
    const float bars = std::max(band(w.xi, 0.54f, 0.61f, 0.06f), band(w.xi, 0.8f, 0.86f, 0.06f)) *
                       smoothstep(0.1f, 0.3f, w.eta / c.wrist_eta);
    return mix(under, mix(wing, bar, bars), upper(n));
  };
  p.arm2 = [=](const vec3&, const vec3& n, const SurfacePoint& s) {
    const WingPoint w = c.wing(s);
    const float outer = smoothstep(0.15f, 0.5f, w.hand) * smoothstep(0.1f, 0.4f, w.xi + w.hand);
    return mix(mix(under, vec3(0.3f, 0.32f, 0.35f), outer), mix(wing, primaries, outer), upper(n));
  };
  return p;
}

// --- house sparrow: warm brown streaked back and wings, white wing bar,
// grey-buff underparts, grey crown with chestnut sides, dark bill
BirdPlumage sparrow(const Context& c) {
  const vec3 brown(0.30f, 0.15f, 0.06f), streak(0.055f, 0.035f, 0.025f);
  const vec3 buff(0.42f, 0.38f, 0.32f), grey(0.26f, 0.26f, 0.27f);
  BirdPlumage p;
  p.body = [=](const vec3& x, const vec3& n, const SurfacePoint& s) {
    const float mantle = band(c.along(x), 0.35f, 0.85f, 0.1f);  // streaked between the wings
    const vec3 back = mix(brown, streak, 0.8f * mantle * smoothstep(0.6f, 0.9f, wave(5 * s.uv.y)));
    return mix(buff, back, smoothstep(0.0f, 0.5f, n.y));
  };
  p.head = [=](const vec3& x, const vec3& n, const SurfacePoint& s) {
    if (s.surface == 1) return vec3(0.06f, 0.05f, 0.05f);
    const vec3 sides = mix(buff, vec3(0.32f, 0.13f, 0.05f), smoothstep(0.3f, 0.7f, std::abs(n.x)));
    vec3 col = mix(sides, grey, smoothstep(0.5f, 0.8f, n.y));  // grey crown
    col = mix(col, streak, smoothstep(0.3f, 0.6f, -n.y) * smoothstep(0.0f, 0.4f, n.z));  // bib
    return mix(col, streak, c.eye(x));
  };
  p.tail = [=](const vec3&, const vec3& n, const SurfacePoint&) {
    return mix(vec3(0.2f, 0.15f, 0.11f), vec3(0.13f, 0.08f, 0.05f), upper(n));
  };
  auto wing = [=](const vec3&, const vec3& n, const SurfacePoint& s) {
    const WingPoint w = c.wing(s);
    // Dark feather centres streak the coverts and tertials.
    const float streaks = smoothstep(0.55f, 0.8f, wave(7 * w.eta)) * smoothstep(0.35f, 0.55f, w.xi);
    vec3 top = mix(brown, streak, 0.85f * streaks);
    top = mix(top, vec3(0.6f, 0.56f, 0.5f),
              band(w.xi, 0.27f, 0.31f, 0.06f) * (1 - smoothstep(0.85f, 1.0f, w.eta / c.wrist_eta)));
    top = mix(top, vec3(0.1f, 0.065f, 0.04f), smoothstep(0.2f, 0.5f, w.hand));  // primaries
    return mix(buff, top, upper(n));
  };
  p.arm1 = wing;
  p.arm2 = wing;
  return p;
}

}  // namespace

BirdPlumage plumage_for(const BirdLook& look, const Planform& plan, const BodyShape& body,
                        const HeadShape& head) {
  const Context c{plan.arm1() / plan.span(), body, head};
  switch (look.plumage) {
    case PlumageKind::Sparrow:
      return sparrow(c);
    case PlumageKind::Pigeon:
      return pigeon(c);
    case PlumageKind::Gull:
      return gull(c);
    case PlumageKind::Albatross:
      return albatross(c);
    case PlumageKind::Buzzard:
      return buzzard(c);
  }
  return pigeon(c);
}

}  // namespace wingbeat::geometry
