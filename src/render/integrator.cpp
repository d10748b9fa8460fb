#include "render/integrator.h"

#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <limits>
#include <mutex>
#include <numbers>
#include <vector>

#include "render/adaptive.h"
#include "render/part_ids.h"
#include "render/sample_rays.h"
#include "render/sampler.h"
#include "render/simd8.h"
#include "render/vector_libm.h"

// F8 (eight floats, one AVX register) goes in and out of helpers that are
// inlined into the AVX and the SSE kernels, never across a real call, so
// GCC's note that its ABI differs with and without AVX does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace wingbeat::render {
namespace {

constexpr int kTile = 16;
constexpr int kLanes = 16;  // pixels per run of primary rays: a tile row
static_assert(kLanes <= RayBlock::kLanes, "a run is traced as one packet");
constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kInf = std::numeric_limits<float>::infinity();

using F4 = float __attribute__((vector_size(16)));  // __m128, with + − × ÷
using simd8::F8;                                    // render/simd8.h
using simd8::sqrt8;
using I8 = int __attribute__((vector_size(32)));

// The row's shaded colours, per lit sample r.
struct Colors {
  std::vector<float> r, g, b;
};

// Diffuse plus a soft normalised Blinn–Phong lobe under the sun, and the sky
// seen along a cosine-weighted direction (its pdf cancels the cosine), for
// lit samples [first, first + 8): the surface from `lit`, the sun's
// direction and the sky direction's height from their rays' blocks, what
// the rays found from the blocked flags. Eight lanes per AVX instruction
// (pairs of SSE ones without AVX), the float operations and the powf calls
// in the order of the one-sample version they replaced.
template <bool kAvx>
[[gnu::always_inline]] inline void shade8(const Environment& env, const glm::vec3& below,
                                          const LitSamples& lit, size_t first, const RayBlock& sun,
                                          const RayBlock& sky, const unsigned char* sun_blocked,
                                          const unsigned char* sky_blocked, Colors& out) {
  const auto load = [](const float* from, F8& v) { std::memcpy(&v, from, sizeof v); };
  const auto open = [](const unsigned char* b, I8& m) {
    using U8 = unsigned char __attribute__((vector_size(8)));
    U8 bytes;
    std::memcpy(&bytes, b, sizeof bytes);
    m = __builtin_convertvector(bytes, F8) == 0.0f;  // −1 where nothing blocked the ray
  };
  const size_t l0 = first % RayBlock::kLanes;
  F8 nx, ny, nz, sx, sy, sz, wx, wy, wz, rough, spec, ax, ay, az, ky, lift, root, power;
  load(lit.nx.data() + first, nx), load(lit.ny.data() + first, ny);
  load(lit.nz.data() + first, nz), load(lit.wx.data() + first, wx);
  load(lit.wy.data() + first, wy), load(lit.wz.data() + first, wz);
  load(lit.roughness.data() + first, rough), load(lit.specular.data() + first, spec);
  load(lit.ax.data() + first, ax), load(lit.ay.data() + first, ay);
  load(lit.az.data() + first, az);
  load(sun.dir_x + l0, sx), load(sun.dir_y + l0, sy), load(sun.dir_z + l0, sz);
  load(sky.dir_y + l0, ky);
  I8 sun_open, sky_open;
  open(sun_blocked + first, sun_open), open(sky_blocked + first, sky_open);
  const F8 zero{};
  const F8 cos_sun = (nx * sx + ny * sy) + nz * sz;
  F8 hx = sx + wx, hy = sy + wy, hz = sz + wz;
  sqrt8<kAvx>((hx * hx + hy * hy) + hz * hz, root);
  const F8 inv = 1.0f / root;
  hx = hx * inv, hy = hy * inv, hz = hz * inv;
  const F8 rough2 = rough * rough, least = zero + 1e-3f;
  const F8 shininess = 2.0f / (least < rough2 ? rough2 : least) - 2.0f;
  const F8 lobe = spec * (shininess + 8) / (8 * kPi);
  const F8 dot_h = (nx * hx + ny * hy) + nz * hz;
  const F8 cos_h = zero < dot_h ? dot_h : zero;
  // cos_h >= 0 and shininess >= 0 (roughness at most 1) keep every lane finite.
  power = vmath::pow_nonneg(cos_h, shininess);
  const I8 lit_sun = sun_open & I8(cos_sun > 0);
  const F8 sp = lobe * power;
  const glm::vec3& e = env.sun_irradiance;
  const F8 tx = ((ax / kPi + sp) * e.x) * cos_sun, ty = ((ay / kPi + sp) * e.y) * cos_sun,
           tz = ((az / kPi + sp) * e.z) * cos_sun;
  // Environment::sky_radiance: above the horizon per lane, below a constant.
  const glm::vec3 dz = env.zenith - env.horizon;
  sqrt8<kAvx>(zero < ky ? ky : zero, lift);  // only kept where ky ≥ 0
  const I8 up = I8(ky >= 0);
  const I8 sky_on = I8{} + (env.sky ? -1 : 0);
  F8 rx = up ? env.horizon.x + dz.x * lift : zero + below.x;
  F8 ry = up ? env.horizon.y + dz.y * lift : zero + below.y;
  F8 rz = up ? env.horizon.z + dz.z * lift : zero + below.z;
  rx = sky_on ? rx : zero, ry = sky_on ? ry : zero, rz = sky_on ? rz : zero;
  // glm::vec3 c(0); c += the sun where lit; c += albedo · sky where open.
  const auto color = [&](const F8& sun_part, const F8& albedo, const F8& sky_part, float* to) {
    F8 c = lit_sun ? zero + sun_part : zero;
    c = sky_open ? c + albedo * sky_part : c;
    std::memcpy(to + first, &c, sizeof c);
  };
  color(tx, ax, rx, out.r.data());
  color(ty, ay, ry, out.g.data());
  color(tz, az, rz, out.b.data());
}

// AVX, not FMA: a fused multiply-add would round differently from the SSE
// path's separate multiply and add, and machines would disagree.
[[gnu::target("avx")]] void shade_avx(const Environment& env, const LitSamples& lit,
                                      const RayBlock* sun, const RayBlock* sky,
                                      const unsigned char* sun_blocked,
                                      const unsigned char* sky_blocked, Colors& out) {
  const glm::vec3 below = env.sky_radiance({0, -1, 0});  // the sky under the horizon, once
  for (size_t r = 0; r < lit.count; r += LitSamples::kWidth)
    shade8<true>(env, below, lit, r, sun[r / RayBlock::kLanes], sky[r / RayBlock::kLanes],
                 sun_blocked, sky_blocked, out);
}

void shade_sse(const Environment& env, const LitSamples& lit, const RayBlock* sun,
               const RayBlock* sky, const unsigned char* sun_blocked,
               const unsigned char* sky_blocked, Colors& out) {
  const glm::vec3 below = env.sky_radiance({0, -1, 0});
  for (size_t r = 0; r < lit.count; r += LitSamples::kWidth)
    shade8<false>(env, below, lit, r, sun[r / RayBlock::kLanes], sky[r / RayBlock::kLanes],
                  sun_blocked, sky_blocked, out);
}

inline float luminance(const glm::vec3& c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;  // Rec. 709
}

struct Pixel {
  glm::vec3 rgb{0};
  float alpha = 0;
  float depth = kInf;
  glm::vec3 normal{0};
  float id = 0;
  SampleMoments moments;  // of the samples' luminance, for adaptive sampling
};

// One tile row's samples, traced kind by kind as a small wavefront: every
// sample's primary ray (one run of the row's pixels per sample, as
// coherent as camera rays get), then every sun and every sky shadow ray,
// packed densely rather than in the primary packets' partly empty lanes.
// Kept per thread and reused, so nothing is allocated per ray or pixel.
struct RowWork {
  std::vector<PixelSampler> samplers;  // per pixel of the row
  // Per item, a sample of a pixel: run by run, sample by sample, pixel by pixel.
  // Their camera rays' origins, directions and times, item by item; the
  // rays themselves are traced from `packet`.
  struct Primaries {
    std::vector<float> ox, oy, oz, dx, dy, dz, time;
    Ray ray(size_t k) const {
      return {{ox[k], oy[k], oz[k]}, {dx[k], dy[k], dz[k]}, 0, 1e30f, time[k]};
    }
    PrimaryArrays at(size_t k) {
      return {&ox[k], &oy[k], &oz[k], &dx[k], &dy[k], &dz[k], &time[k]};
    }
  } prim;
  HitBlock packet{};  // the run being traced, as Embree takes it (kLanes ≤ 16)
  std::vector<SurfaceHit> hits;
  std::vector<int> shadow;  // item → its lit sample (and shadow rays' index), −1: it sees the sky
  LitSamples lit;           // per lit sample: its surface, then (by `item`) the other way
  Colors color;             // per lit sample: its shaded colour
  std::vector<RayBlock> sun, sky;  // shadow ray index i: lane i % 16 of block i / 16
  std::vector<unsigned char> sun_blocked, sky_blocked;
  // Per pixel of the tile row, its compositing samples so far (every batch's
  // under adaptive sampling), handed to the film once the pixel is done.
  std::array<std::vector<CompositingSample>, kTile> compositing;
};

// The row being rendered: pixels [x0, x_end) of row y, spp samples each,
// numbered from first_sample. With `xs` (adaptive sampling) the pixels are
// xs[0 … x_end − 1] instead, x0 = 0. Each sample adds `weight` to its pixel.
struct RowSpan {
  int y, x0, x_end, spp;
  const int* xs = nullptr;
  std::uint32_t first_sample = 0;
  float weight = 1.0f / static_cast<float>(spp);
  int x_of(int x) const { return xs ? xs[x] : x; }  // x from x0 to x_end − 1: the pixel's own
  size_t items() const { return static_cast<size_t>(x_end - x0) * spp; }
  // Item index of (pixel i of the run starting at x, sample s).
  size_t item(int x, int count, int s, int i) const {
    return static_cast<size_t>(x - x0) * spp + static_cast<size_t>(s) * count + i;
  }
};

// The row's per-pixel samplers and room for every item's rays.
void prepare_row(const IntegratorSettings& st, const RowSpan& row, RowWork& w) {
  const size_t items = row.items();
  w.samplers.clear();
  for (int x = row.x0; x < row.x_end; ++x)
    w.samplers.emplace_back(st.seed, st.frame, static_cast<std::uint32_t>(row.x_of(x)),
                            static_cast<std::uint32_t>(row.y));
  // primary_rays writes up to seven elements past a run's last ray.
  for (std::vector<float>* f :
       {&w.prim.ox, &w.prim.oy, &w.prim.oz, &w.prim.dx, &w.prim.dy, &w.prim.dz, &w.prim.time})
    f->resize(items + 8);
  w.hits.resize(items);
  w.shadow.resize(items);
  // At most one of each per item; `shadows` are in use.
  w.sun.resize((items + RayBlock::kLanes - 1) / RayBlock::kLanes);
  w.sky.resize(w.sun.size());
  w.lit.resize(items);
  for (std::vector<float>* c : {&w.color.r, &w.color.g, &w.color.b}) c->resize(w.lit.px.size());
}

// Every sample's primary ray, one run of the row's pixels per sample,
// written into one packet as it is made and traced from there.
void trace_primaries(const World& world, const ShutterCameras& cams, const IntegratorSettings& st,
                     const RowSpan& row, RowWork& w) {
  for (int x = row.x0; x < row.x_end; x += kLanes) {
    const int count = std::min(kLanes, row.x_end - x);
    for (int s = 0; s < row.spp; ++s) {
      const size_t first = row.item(x, count, s, 0);
      const PrimaryArrays arrays = w.prim.at(first);
      primary_rays(cams, st, &w.samplers[x - row.x0], x, row.y,
                   row.first_sample + static_cast<std::uint32_t>(s), count, nullptr,
                   row.xs ? row.xs + x : nullptr, &w.packet.ray, &arrays);
      world.intersect_block(w.packet, count, &w.hits[first]);
    }
  }
}

// The filtered checker of every lit sample on the ground, read from the
// lit samples' arrays eight lanes at a time; shading reads it, the shadow
// rays do not.
void ground_albedos(const Environment& env, const PixelFootprint& fp, LitSamples& lit) {
  GroundLanes g;
  g.count = lit.count;
  g.ox = lit.ox.data(), g.oy = lit.oy.data(), g.oz = lit.oz.data();
  g.wx = lit.wx.data(), g.wy = lit.wy.data(), g.wz = lit.wz.data();
  g.x = lit.px.data(), g.z = lit.pz.data(), g.ground = lit.ground.data();
  g.r = lit.ax.data(), g.g = lit.ay.data(), g.b = lit.az.data();
  filtered_ground_albedos(env, fp, g);
}

// Item k as lit sample r, if its primary ray meets a surface (find_surface:
// the scene's hit or the ground plane, whichever is nearer), with the
// sampler's sun and sky pairs; false where it sees the sky.
bool add_lit_sample(const Environment& env, const Ray& prim, const SurfaceHit& hit,
                    const PixelSampler& sampler, std::uint32_t s, size_t k, LitSamples& lit) {
  const float tg = env.intersect_ground(prim.org, prim.dir);
  const bool scene = hit.kind != SurfaceHit::Kind::None;
  const size_t r = lit.count;
  float t;
  if (scene && (tg < 0 || hit.t < tg)) {
    t = hit.t;
    lit.nx[r] = hit.normal.x, lit.ny[r] = hit.normal.y, lit.nz[r] = hit.normal.z;
    lit.ax[r] = hit.albedo.x, lit.ay[r] = hit.albedo.y, lit.az[r] = hit.albedo.z;
    lit.specular[r] = hit.specular, lit.roughness[r] = hit.roughness;
    lit.ground[r] = 0;
  } else if (tg >= 0) {
    t = tg;
    lit.nx[r] = 0, lit.ny[r] = 1, lit.nz[r] = 0;
    lit.specular[r] = 0.02f, lit.roughness[r] = 0.8f;  // the albedo: ground_albedos
    lit.ground[r] = 1;
  } else {
    return false;
  }
  const glm::vec3 p = prim.org + t * prim.dir;
  lit.px[r] = p.x, lit.py[r] = p.y, lit.pz[r] = p.z, lit.t[r] = t;
  lit.wx[r] = -prim.dir.x, lit.wy[r] = -prim.dir.y, lit.wz[r] = -prim.dir.z;
  lit.ox[r] = prim.org.x, lit.oy[r] = prim.org.y, lit.oz[r] = prim.org.z;
  lit.time[r] = prim.time;
  const glm::vec2 u1 = sampler.get2(s, dim2::kSun), u2 = sampler.get2(s, dim2::kSky);
  lit.u1x[r] = u1.x, lit.u1y[r] = u1.y, lit.u2x[r] = u2.x, lit.u2y[r] = u2.y;
  lit.item[r] = static_cast<std::uint32_t>(k);
  ++lit.count;
  return true;
}

// The items whose primary ray found a surface, as lit samples with their
// sun and sky shadow rays and, on the ground, its albedo; returns how many.
size_t batch_lit_samples(const Environment& env, const PixelFootprint& fp, const RowSpan& row,
                         RowWork& w) {
  w.lit.count = 0;
  for (int x = row.x0; x < row.x_end; x += kLanes) {
    const int count = std::min(kLanes, row.x_end - x);
    for (int s = 0; s < row.spp; ++s)
      for (int i = 0; i < count; ++i) {
        const size_t k = row.item(x, count, s, i);
        const size_t r = w.lit.count;
        w.shadow[k] = add_lit_sample(env, w.prim.ray(k), w.hits[k], w.samplers[x - row.x0 + i],
                                     row.first_sample + static_cast<std::uint32_t>(s), k, w.lit)
                          ? static_cast<int>(r)
                          : -1;
      }
  }
  w.lit.pad();  // ground_albedos reads whole groups of eight
  ground_albedos(env, fp, w.lit);
  w.lit.pad();  // and the padding takes the last sample's albedo
  shadow_rays(env, w.lit, w.sun.data(), w.sky.data());
  return w.lit.count;
}

// Every lit item's sun and sky shadow rays, packed densely.
void trace_shadows(const World& world, size_t items, size_t shadows, RowWork& w) {
  // Shading reads whole groups of eight: room for the padding lanes too.
  w.sun_blocked.resize(std::max(items, w.lit.px.size()));
  w.sky_blocked.resize(w.sun_blocked.size());
  world.occluded_blocks(w.sun.data(), shadows, w.sun_blocked.data());
  world.occluded_blocks(w.sky.data(), shadows, w.sky_blocked.data());
}

// Each lit item's colour from its surface and what its shadow rays found;
// the shadow rays' directions are read eight lanes at a time from their blocks.
void shade(const Environment& env, RowWork& w) {
  static const bool avx = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx") != 0;
  }();
  (avx ? shade_avx : shade_sse)(env, w.lit, w.sun.data(), w.sky.data(), w.sun_blocked.data(),
                                w.sky_blocked.data(), w.color);
}

// The samples into the row's pixels: colour, alpha and the nearest surface's AOVs.
void accumulate(const Environment& env, const RowSpan& row, const RowWork& w, Pixel* out,
                bool moments) {
  const float inv_spp = row.weight;
  // Environment::sky_radiance inline, its constants found once per row (the
  // same operations: the call was 0.5 % of a frame).
  const glm::vec3 below = env.sky_radiance({0, -1, 0}), rise = env.zenith - env.horizon;
  const auto sky_radiance = [&](float dy) {
    if (!env.sky) return glm::vec3(0);
    return dy >= 0 ? env.horizon + rise * std::sqrt(dy) : below;
  };
  for (int x = row.x0; x < row.x_end; x += kLanes) {
    const int count = std::min(kLanes, row.x_end - x);
    for (int i = 0; i < count; ++i) {
      Pixel& px = out[x - row.x0 + i];
      for (int s = 0; s < row.spp; ++s) {
        const size_t k = row.item(x, count, s, i);
        if (w.shadow[k] < 0) {
          const glm::vec3 sky = sky_radiance(w.prim.dy[k]);
          if (moments) px.moments.add(luminance(sky));
          px.rgb += sky * inv_spp;
          px.alpha += (env.sky ? 1.0f : 0.0f) * inv_spp;
          continue;
        }
        const size_t r = static_cast<size_t>(w.shadow[k]);
        const glm::vec3 c(w.color.r[r], w.color.g[r], w.color.b[r]);
        // A NaN never reaches the film: a degenerate normal drops one sample.
        if (std::isfinite(c.r + c.g + c.b)) {
          px.rgb += c * inv_spp;
          if (moments) px.moments.add(luminance(c));
        } else if (moments) {
          px.moments.add(0);
        }
        px.alpha += inv_spp;
        // AOVs keep the nearest surface any sample saw.
        const LitSamples& lit = w.lit;
        if (lit.t[r] < px.depth) {
          const SurfaceHit& h = w.hits[k];
          px.depth = lit.t[r];
          px.normal = {lit.nx[r], lit.ny[r], lit.nz[r]};
          px.id = !lit.ground[r] && h.kind == SurfaceHit::Kind::Bird
                      ? static_cast<float>(frame_id(h.bird, h.part))
                      : 0.0f;
        }
      }
    }
  }
}

// The row's samples as the compositing film takes them, appended to each
// pixel's list in RowWork (slot: the pixel's x − tile_x0).
void collect_compositing(const RowSpan& row, int tile_x0, RowWork& w) {
  for (int x = row.x0; x < row.x_end; x += kLanes) {
    const int count = std::min(kLanes, row.x_end - x);
    for (int i = 0; i < count; ++i) {
      auto& samples = w.compositing[static_cast<size_t>(row.x_of(x + i) - tile_x0)];
      for (int s = 0; s < row.spp; ++s) {
        const size_t k = row.item(x, count, s, i);
        CompositingSample c;
        c.time = w.prim.time[k];
        if (w.shadow[k] >= 0) {  // else the sky
          const size_t r = static_cast<size_t>(w.shadow[k]);
          const LitSamples& lit = w.lit;
          const SurfaceHit& h = w.hits[k];
          c.hit = true;
          if (!lit.ground[r] && h.kind == SurfaceHit::Kind::Bird) c.bird = h.bird, c.part = h.part;
          c.t = lit.t[r];
          c.position = {lit.px[r], lit.py[r], lit.pz[r]};
        }
        samples.push_back(c);
      }
    }
  }
}

// Each pixel of the tile row [x0, x_end) to the film, its list emptied.
void store_compositing(int y, int x0, int x_end, RowWork& w, CompositingFilm& film) {
  for (int x = x0; x < x_end; ++x) {
    auto& samples = w.compositing[static_cast<size_t>(x - x0)];
    film.store(x, y, samples);
    samples.clear();
  }
}

// One tile row, layered as pbrt layers Render → Li: trace the primaries,
// batch the lit samples, trace their shadows, shade, accumulate.
void render_row(const World& world, const ShutterCameras& cams, const Environment& env,
                const PixelFootprint& fp, const IntegratorSettings& st, int y, int x0, int x_end,
                RowWork& w, Pixel* out, double& rays) {
  const RowSpan row{y, x0, x_end, st.spp};
  prepare_row(st, row, w);
  trace_primaries(world, cams, st, row, w);
  const size_t shadows = batch_lit_samples(env, fp, row, w);
  trace_shadows(world, row.items(), shadows, w);
  rays += static_cast<double>(row.items() + 2 * shadows);
  shade(env, w);
  accumulate(env, row, w, out, false);
  if (st.compositing) {
    collect_compositing(row, x0, w);
    store_compositing(y, x0, x_end, w, *st.compositing);
  }
}

// One tile row with adaptive sampling: every pixel takes a first batch,
// then batch after batch only the pixels whose relative error is still
// above the threshold, until spp. Each pass is a row of the active pixels
// alone, so converged pixels trace nothing more; a pixel's samples, and so
// its decisions, are the same whatever else is in its row or thread.
void render_row_adaptive(const World& world, const ShutterCameras& cams, const Environment& env,
                         const PixelFootprint& fp, const IntegratorSettings& st, int y, int x0,
                         int x_end, RowWork& w, Pixel* out, double& rays, double& samples) {
  const int batch = adaptive_batch(st.min_spp, st.spp);
  int xs[kTile], active = x_end - x0;
  for (int i = 0; i < active; ++i) xs[i] = x0 + i;
  Pixel pass[kTile];
  for (int done = 0; active > 0 && done < st.spp;) {
    const int n = std::min(batch, st.spp - done);
    RowSpan row{y, 0, active, n, xs, static_cast<std::uint32_t>(done), 1.0f};
    for (int i = 0; i < active; ++i) pass[i] = Pixel{};
    prepare_row(st, row, w);
    trace_primaries(world, cams, st, row, w);
    const size_t shadows = batch_lit_samples(env, fp, row, w);
    trace_shadows(world, row.items(), shadows, w);
    rays += static_cast<double>(row.items() + 2 * shadows);
    samples += static_cast<double>(row.items());
    shade(env, w);
    accumulate(env, row, w, pass, true);
    if (st.compositing) collect_compositing(row, x0, w);
    done += n;
    int still = 0;
    for (int i = 0; i < active; ++i) {
      Pixel& px = out[xs[i] - x0];
      const Pixel& p = pass[i];
      px.rgb += p.rgb, px.alpha += p.alpha;
      px.moments.merge(p.moments);
      if (p.depth < px.depth) px.depth = p.depth, px.normal = p.normal, px.id = p.id;
      if (relative_error(px.moments) >= st.noise_threshold) xs[still++] = xs[i];
    }
    active = still;
  }
  for (int i = 0; i < x_end - x0; ++i) {
    Pixel& px = out[i];
    const float inv = 1.0f / static_cast<float>(std::max(px.moments.n, 1));
    px.rgb *= inv, px.alpha *= inv;
  }
  if (st.compositing) store_compositing(y, x0, x_end, w, *st.compositing);
}

}  // namespace

image::FrameImage integrate(const World& world, const ShutterCameras& camera,
                            const Environment& env, const IntegratorSettings& st,
                            RenderStats& stats) {
  const auto start = std::chrono::steady_clock::now();
  image::FrameImage img;
  img.width = st.width;
  img.height = st.height;
  const size_t n = img.pixel_count();
  img.rgba.assign(4 * n, 0.0f);
  img.depth.assign(n, kInf);
  img.normal.assign(n, glm::vec3(0));
  img.id.assign(n, 0.0f);
  const int tiles_x = (st.width + kTile - 1) / kTile, tiles_y = (st.height + kTile - 1) / kTile;
  const PixelFootprint fp = pixel_footprint(camera.open, st.width, st.height);
  std::atomic<double> total_rays{0}, total_samples{0};
  const int threads = st.threads > 0 ? st.threads : tbb::task_arena::automatic;
  tbb::task_arena arena(threads);
  tbb::enumerable_thread_specific<RowWork> work;
  std::mutex tile_mutex;  // one tile_done call at a time, counts in order
  int tiles_finished = 0;
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1), [&](const auto& range) {
      // Denormals are slow and never matter for a picture.
      _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
      _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
      double rays = 0, samples = 0;
      RowWork& w = work.local();
      Pixel row[kTile];
      for (int t = range.begin(); t != range.end(); ++t) {
        if (st.cancel && st.cancel->load(std::memory_order_relaxed)) break;
        const int tx = t % tiles_x, ty = t / tiles_x;
        const int x0 = tx * kTile, x_end = std::min(st.width, (tx + 1) * kTile);
        for (int y = ty * kTile; y < std::min(st.height, (ty + 1) * kTile); ++y) {
          for (Pixel& p : row) p = Pixel{};
          if (st.noise_threshold > 0) {
            render_row_adaptive(world, camera, env, fp, st, y, x0, x_end, w, row, rays, samples);
          } else {
            render_row(world, camera, env, fp, st, y, x0, x_end, w, row, rays);
            samples += double(x_end - x0) * st.spp;
          }
          for (int i = 0; i < x_end - x0; ++i) {
            const size_t idx = static_cast<size_t>(y) * st.width + x0 + i;
            img.rgba[4 * idx + 0] = row[i].rgb.r;
            img.rgba[4 * idx + 1] = row[i].rgb.g;
            img.rgba[4 * idx + 2] = row[i].rgb.b;
            img.rgba[4 * idx + 3] = row[i].alpha;
            img.depth[idx] = row[i].depth;
            img.normal[idx] = row[i].normal;
            img.id[idx] = row[i].id;
          }
        }
        if (st.tile_done) {
          const std::lock_guard<std::mutex> lock(tile_mutex);
          (*st.tile_done)(++tiles_finished, tiles_x * tiles_y);
        }
      }
      double cur = total_rays.load();
      while (!total_rays.compare_exchange_weak(cur, cur + rays)) {
      }
      cur = total_samples.load();
      while (!total_samples.compare_exchange_weak(cur, cur + samples)) {
      }
    });
  });
  stats.rays = total_rays.load();
  stats.samples = total_samples.load();
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return img;
}

}  // namespace wingbeat::render
