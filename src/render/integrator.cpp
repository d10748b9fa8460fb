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
#include <glm/geometric.hpp>
#include <limits>
#include <mutex>
#include <numbers>
#include <vector>

#include "render/adaptive.h"
#include "render/part_ids.h"
#include "render/sample_rays.h"
#include "render/sampler.h"
#include "render/vector_libm.h"

namespace wingbeat::render {
namespace {

constexpr int kTile = 16;
constexpr int kLanes = 16;  // pixels per run of primary rays: a tile row
static_assert(kLanes <= RayBlock::kLanes, "a run is traced as one packet");
constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kInf = std::numeric_limits<float>::infinity();

using F4 = float __attribute__((vector_size(16)));  // __m128, with + − × ÷

// std::max(a, b) is (a < b) ? b : a, which is maxps(b, a).
inline F4 max_of(F4 a, F4 b) {
  return _mm_max_ps(b, a);
}

// Diffuse plus a soft normalised Blinn–Phong lobe under the sun, and the sky
// seen along a cosine-weighted direction (its pdf cancels the cosine), for
// n ≤ 4 lit samples: lane[i], wo[i] (towards the eye), lane i of the sun
// direction wsun and of the sky direction's height ky … belong to sample
// i, its colour goes to out[i] (lanes from n on are copies of the last). Four lanes per SSE
// instruction, with the float operations, their order and the powf calls of the one-sample version
// it replaced (images unchanged to the bit).
void shade4(const Environment& env, const Lane* const* lane, const glm::vec3* wo,
            const F4 (&wsun)[3], const unsigned char* sun_blocked, F4 ky,
            const unsigned char* sky_blocked, int n, glm::vec3* out) {
  // Zeroed: GCC 12 otherwise warns (maybe-uninitialized) on the per-lane
  // stores below once shade4 is inlined; every lane is written before use.
  F4 nx{}, ny{}, nz{}, ax{}, ay{}, az{}, spec{}, rough{}, ox{}, oy{}, oz{};
  for (int i = 0; i < 4; ++i) {
    const int k = std::min(i, n - 1);  // lanes past the end repeat the last one
    const SurfaceHit& h = lane[k]->surface;
    nx[i] = h.normal.x, ny[i] = h.normal.y, nz[i] = h.normal.z;
    ax[i] = h.albedo.x, ay[i] = h.albedo.y, az[i] = h.albedo.z;
    spec[i] = h.specular, rough[i] = h.roughness;
    ox[i] = wo[k].x, oy[i] = wo[k].y, oz[i] = wo[k].z;
  }
  const F4 sx = wsun[0], sy = wsun[1], sz = wsun[2];
  const F4 zero = {0, 0, 0, 0};
  const F4 cos_sun = (nx * sx + ny * sy) + nz * sz;
  F4 hx = sx + ox, hy = sy + oy, hz = sz + oz;
  const F4 inv = 1.0f / F4(_mm_sqrt_ps((hx * hx + hy * hy) + hz * hz));
  hx = hx * inv, hy = hy * inv, hz = hz * inv;
  const F4 shininess = 2.0f / max_of(F4{1e-3f, 1e-3f, 1e-3f, 1e-3f}, rough * rough) - 2.0f;
  const F4 lobe = spec * (shininess + 8) / (8 * kPi);
  const F4 cos_h = max_of(zero, (nx * hx + ny * hy) + nz * hz);
  bool lit[4];
  // pow for all four lanes at once (render/vector_libm.h); unlit lanes are
  // not read. cos_h >= 0 and shininess > -2 keep every lane finite.
  const F4 power = pow4(cos_h, shininess);
  for (int i = 0; i < n; ++i) lit[i] = !sun_blocked[i] && cos_sun[i] > 0;
  const F4 sp = lobe * power;
  const glm::vec3& e = env.sun_irradiance;
  const F4 tx = ((ax / kPi + sp) * e.x) * cos_sun, ty = ((ay / kPi + sp) * e.y) * cos_sun,
           tz = ((az / kPi + sp) * e.z) * cos_sun;
  // Environment::sky_radiance: above the horizon per lane, below a constant.
  const glm::vec3 dz = env.zenith - env.horizon, below = env.sky_radiance({0, -1, 0});
  const F4 root = _mm_sqrt_ps(max_of(zero, ky));  // only read where ky ≥ 0
  const F4 rx = env.horizon.x + dz.x * root, ry = env.horizon.y + dz.y * root,
           rz = env.horizon.z + dz.z * root;
  for (int i = 0; i < n; ++i) {
    glm::vec3 c(0);
    if (lit[i]) c += glm::vec3(tx[i], ty[i], tz[i]);
    if (!sky_blocked[i]) {
      const glm::vec3 sky = !env.sky     ? glm::vec3(0)
                            : ky[i] >= 0 ? glm::vec3(rx[i], ry[i], rz[i])
                                         : below;
      c += lane[i]->surface.albedo * sky;
    }
    out[i] = c;
  }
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
  std::vector<Ray> prim;
  HitBlock packet{};  // the run being traced, as Embree takes it (kLanes ≤ 16)
  std::vector<SurfaceHit> hits;
  std::vector<Lane> lanes;
  std::vector<int> shadow;       // item → its sun and sky rays' index, −1 where it sees the sky
  std::vector<int> lit;          // the other way: shadow ray index → item
  std::vector<glm::vec3> color;  // per shadow ray index: the sample's shaded colour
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
  w.prim.resize(items);
  w.hits.resize(items);
  w.lanes.resize(items);
  w.shadow.resize(items);
  // At most one of each per item; `shadows` are in use.
  w.sun.resize((items + RayBlock::kLanes - 1) / RayBlock::kLanes);
  w.sky.resize(w.sun.size());
  w.lit.resize(items);
  w.color.resize(items);
}

// Every sample's primary ray, one run of the row's pixels per sample,
// written into one packet as it is made and traced from there.
void trace_primaries(const World& world, const ShutterCameras& cams, const IntegratorSettings& st,
                     const RowSpan& row, RowWork& w) {
  for (int x = row.x0; x < row.x_end; x += kLanes) {
    const int count = std::min(kLanes, row.x_end - x);
    for (int s = 0; s < row.spp; ++s) {
      const size_t first = row.item(x, count, s, 0);
      primary_rays(cams, st, &w.samplers[x - row.x0], x, row.y,
                   row.first_sample + static_cast<std::uint32_t>(s), count, &w.prim[first],
                   row.xs ? row.xs + x : nullptr, &w.packet.ray);
      world.intersect_block(w.packet, &w.prim[first], count, &w.hits[first]);
    }
  }
}

// The filtered checker of every lit item on the ground, four at a time
// (filtered_ground_albedo4); shading reads it, the shadow rays do not.
void ground_albedos(const Environment& env, const PixelFootprint& fp, size_t shadows, RowWork& w) {
  const Ray* prim[4];
  const glm::vec3* p[4];
  glm::vec3* out[4];
  int n = 0;
  for (size_t r = 0; r < shadows; ++r) {
    const size_t k = static_cast<size_t>(w.lit[r]);
    Lane& l = w.lanes[k];
    if (!l.ground) continue;
    prim[n] = &w.prim[k], p[n] = &l.position, out[n] = &l.surface.albedo;
    if (++n == 4) filtered_ground_albedo4(env, fp, prim, p, n, out), n = 0;
  }
  if (n > 0) filtered_ground_albedo4(env, fp, prim, p, n, out);
}

// The items whose primary ray found a surface, given their sun and sky
// shadow rays and, on the ground, its albedo; returns how many.
size_t batch_lit_samples(const Environment& env, const PixelFootprint& fp, const RowSpan& row,
                         RowWork& w) {
  size_t shadows = 0;
  // Lit items four at a time: shadow_rays4 does each batch's arithmetic in
  // SSE lanes.
  const Lane* batch_lane[4];
  const PixelSampler* batch_sampler[4];
  std::uint32_t batch_s[4];
  float batch_time[4];
  int batched = 0;
  auto flush = [&] {
    // first is a multiple of four: the batch fills lanes of one block.
    const size_t first = shadows - static_cast<size_t>(batched), b = first / RayBlock::kLanes;
    shadow_rays4(env, batch_lane, batch_sampler, batch_s, batch_time, batched, w.sun[b], w.sky[b],
                 static_cast<int>(first % RayBlock::kLanes));
    batched = 0;
  };
  for (int x = row.x0; x < row.x_end; x += kLanes) {
    const int count = std::min(kLanes, row.x_end - x);
    for (int s = 0; s < row.spp; ++s)
      for (int i = 0; i < count; ++i) {
        const size_t k = row.item(x, count, s, i);
        w.shadow[k] = -1;
        if (!find_surface(env, w.prim[k], w.hits[k], w.lanes[k])) continue;
        w.shadow[k] = static_cast<int>(shadows);
        w.lit[shadows] = static_cast<int>(k);
        batch_lane[batched] = &w.lanes[k];
        batch_sampler[batched] = &w.samplers[x - row.x0 + i];
        batch_s[batched] = row.first_sample + static_cast<std::uint32_t>(s);
        batch_time[batched] = w.prim[k].time;
        ++batched;
        ++shadows;
        if (batched == 4) flush();
      }
  }
  if (batched > 0) flush();
  ground_albedos(env, fp, shadows, w);
  return shadows;
}

// Every lit item's sun and sky shadow rays, packed densely.
void trace_shadows(const World& world, size_t items, size_t shadows, RowWork& w) {
  w.sun_blocked.resize(items);
  w.sky_blocked.resize(items);
  world.occluded_blocks(w.sun.data(), shadows, w.sun_blocked.data());
  world.occluded_blocks(w.sky.data(), shadows, w.sky_blocked.data());
}

// Each lit item's colour from its surface and what its shadow rays found;
// the shadow rays' directions are read four lanes at a time from their blocks.
void shade(const Environment& env, size_t shadows, RowWork& w) {
  for (size_t first = 0; first < shadows; first += 4) {
    const int n = static_cast<int>(std::min<size_t>(4, shadows - first));
    const Lane* lane[4];
    glm::vec3 wo[4];
    for (int i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(w.lit[first + i]);
      lane[i] = &w.lanes[k];
      wo[i] = -w.prim[k].dir;
    }
    const RayBlock &sun = w.sun[first / RayBlock::kLanes], &sky = w.sky[first / RayBlock::kLanes];
    const size_t l = first % RayBlock::kLanes;
    const F4 wsun[3] = {_mm_load_ps(sun.dir_x + l), _mm_load_ps(sun.dir_y + l),
                        _mm_load_ps(sun.dir_z + l)};
    shade4(env, lane, wo, wsun, &w.sun_blocked[first], _mm_load_ps(sky.dir_y + l),
           &w.sky_blocked[first], n, &w.color[first]);
  }
}

// The samples into the row's pixels: colour, alpha and the nearest surface's AOVs.
void accumulate(const Environment& env, const RowSpan& row, const RowWork& w, Pixel* out,
                bool moments) {
  const float inv_spp = row.weight;
  for (int x = row.x0; x < row.x_end; x += kLanes) {
    const int count = std::min(kLanes, row.x_end - x);
    for (int i = 0; i < count; ++i) {
      Pixel& px = out[x - row.x0 + i];
      for (int s = 0; s < row.spp; ++s) {
        const size_t k = row.item(x, count, s, i);
        const Ray& prim = w.prim[k];
        const Lane& l = w.lanes[k];
        if (w.shadow[k] < 0) {
          const glm::vec3 sky = env.sky_radiance(prim.dir);
          if (moments) px.moments.add(luminance(sky));
          px.rgb += sky * inv_spp;
          px.alpha += (env.sky ? 1.0f : 0.0f) * inv_spp;
          continue;
        }
        const size_t r = static_cast<size_t>(w.shadow[k]);
        const glm::vec3& c = w.color[r];
        // A NaN never reaches the film: a degenerate normal drops one sample.
        if (std::isfinite(c.r + c.g + c.b)) {
          px.rgb += c * inv_spp;
          if (moments) px.moments.add(luminance(c));
        } else if (moments) {
          px.moments.add(0);
        }
        px.alpha += inv_spp;
        // AOVs keep the nearest surface any sample saw.
        if (l.surface.t < px.depth) {
          px.depth = l.surface.t;
          px.normal = l.surface.normal;
          px.id = l.surface.kind == SurfaceHit::Kind::Bird
                      ? static_cast<float>(frame_id(l.surface.bird, l.surface.part))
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
        c.time = w.prim[k].time;
        if (w.shadow[k] >= 0) {  // else the sky
          const Lane& l = w.lanes[k];
          c.hit = true;
          if (l.surface.kind == SurfaceHit::Kind::Bird)
            c.bird = l.surface.bird, c.part = l.surface.part;
          c.t = l.surface.t;
          c.position = l.position;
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
  shade(env, shadows, w);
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
    shade(env, shadows, w);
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
