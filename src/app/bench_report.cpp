// The benchmark's table and JSON, and the targets of issue 7 they are held to.
#include <cmath>
#include <cstdio>
#include <string>

#include "app/bench_result.h"
#include "util/format.h"
#include "util/json_text.h"

namespace wingbeat::app {
namespace {

// The targets as ratios, so that they hold on any machine.
constexpr double kEfficiencyTarget = 0.8;
constexpr double kUpdateShareTarget = 0.02;
constexpr double kFlockUpdateTargetMs = 10;
constexpr int kFlockTargetBirds = 1000;
constexpr double kMotionTarget = 10e6;     // bird-frames per second, one core
constexpr double kScalingPerThread = 0.9;  // 1.8 on 2 cores
constexpr double kRssTargetMb = 1024;
constexpr double kClipFrameRatioTarget = 1.05;  // issue 15: writing hides behind rendering

double scaling_target(int threads) {
  return kScalingPerThread * threads;
}

const char* verdict(bool ok) {
  return ok ? "ok" : "MISS";
}

std::string quoted(const std::string& s) {
  return image::json_string(s);
}

std::string num(double v) {
  return image::json_number(v, 6);
}

std::string fmt(const char* format, double v) {
  return util::format(format, v);
}

// "rtcOccluded8 coherent" → "8c", for the table's one line per ray kind.
std::string short_name(std::string name) {
  for (const char* prefix : {"rtcIntersect", "rtcOccluded"})
    if (name.rfind(prefix, 0) == 0) name = name.substr(std::string(prefix).size());
  const std::string coherent = " coherent";
  if (name.size() > coherent.size() && name.ends_with(coherent))
    name = name.substr(0, name.size() - coherent.size()) + "c";
  return name;
}

std::optional<double> flock_update_ms(const BenchResult& r, int birds) {
  for (const auto& [n, s] : r.flock_update_seconds)
    if (n == birds) return s * 1e3;
  return std::nullopt;
}

void row(std::FILE* out, const std::string& what, const std::string& value,
         const std::string& target = "", const char* check = "") {
  std::fprintf(out, "%-38s %-24s %-12s %s\n", what.c_str(), value.c_str(), target.c_str(), check);
}

}  // namespace

void print_bench_table(const BenchResult& r, std::FILE* out) {
  const BenchMachine& m = r.machine;
  std::fprintf(out, "wingbeat bench: %s, frame %d, %dx%d, %d spp, %d thread%s\n", r.scene.c_str(),
               r.frame, r.width, r.height, r.spp, r.threads, r.threads == 1 ? "" : "s");
  if (r.cpu_time) std::fprintf(out, "clock: this thread's CPU time (--cpu-time)\n");
  std::fprintf(out, "machine: %s, %d hardware threads, load %.1f -> %.1f; Embree %s %s; %s\n\n",
               m.cpu.c_str(), m.cores, m.load_before, m.load_after, m.embree.c_str(), m.isa.c_str(),
               m.compiler.c_str());
  row(out, "measure", "value", "target");
  row(out, "Embree alone, this frame's rays", fmt("%.2f Mrays/s", r.limit.mrays));
  for (const render::KindLimit& k : r.limit.kinds) {
    std::string line;
    for (size_t i = 0; i < k.methods.size(); ++i)
      line += (i ? "  " : "") + short_name(k.methods[i].name) + (i == k.best ? "*" : "") + " " +
              fmt("%.2f", k.methods[i].mrays);
    std::fprintf(out, "  %-7s %9zu rays, Mrays/s: %s\n", k.kind.c_str(), k.rays, line.c_str());
  }
  std::fprintf(out, "  (%d of %d samples per pixel; * = fastest, counted in the limit)\n",
               r.limit.samples, r.spp);
  row(out, "renderer, same frame", fmt("%.2f Mrays/s", r.render_mrays()));
  row(out, "render efficiency", fmt("%.3f", r.efficiency()), fmt(">= %.2g", kEfficiencyTarget),
      verdict(r.efficiency() >= kEfficiencyTarget));
  if (const auto e = r.efficiency_avx2())
    row(out, "render efficiency, Embree on AVX2",
        fmt("%.3f", *e) + fmt(" (%.2f", *r.render_avx2_mrays) + fmt("/%.2f)", *r.limit_avx2_mrays),
        fmt(">= %.2g", kEfficiencyTarget), verdict(*e >= kEfficiencyTarget));
  else
    row(out, "render efficiency, Embree on AVX2", "not measured (no AVX2)");
  row(out, "frame: update + integrate", fmt("%.1f ms", r.frame_seconds * 1e3));
  row(out, "  update: pose, transforms, commit",
      fmt("%.3f ms", r.update_seconds * 1e3) + fmt(" = %.3f %%", 100 * r.update_share()),
      fmt("<= %.0f %%", 100 * kUpdateShareTarget), verdict(r.update_share() <= kUpdateShareTarget));
  row(out, "  write (outside the frame)", fmt("%.1f ms", r.write_seconds * 1e3));
  row(out, "clip of " + std::to_string(r.clip_frames) + " frames on disk, per frame",
      fmt("%.3f x the render", r.clip_frame_ratio()), fmt("<= %.2f", kClipFrameRatioTarget),
      verdict(r.clip_frame_ratio() <= kClipFrameRatioTarget));
  std::string sizes, times;
  for (const auto& [n, s] : r.flock_update_seconds) {
    sizes += (sizes.empty() ? "" : " / ") + std::to_string(n);
    times += (times.empty() ? "" : " / ") + fmt("%.2f", s * 1e3);
  }
  const std::optional<double> big = flock_update_ms(r, kFlockTargetBirds);
  row(out, "update, flock of " + sizes + " birds", times + " ms",
      big ? fmt("<= %.0f ms", kFlockUpdateTargetMs) : "",
      big ? verdict(*big <= kFlockUpdateTargetMs) : "");
  row(out, "motion, one core", fmt("%.2f M bird-frames/s", r.motion_poses_per_second * 1e-6),
      fmt(">= %.0f M", kMotionTarget * 1e-6), verdict(r.motion_poses_per_second >= kMotionTarget));
  row(out, "motion, one core, pose() one at a time",
      fmt("%.2f M bird-frames/s", r.motion_scalar_poses_per_second * 1e-6),
      "batched " + fmt("%.2f x", r.motion_poses_per_second / r.motion_scalar_poses_per_second) +
          " (" + r.motion_simd + ")");
  if (r.threads > 1)
    row(out, "thread scaling, 1 -> " + std::to_string(r.threads) + " threads",
        fmt("%.2f", r.thread_scaling()), fmt(">= %.2g", scaling_target(r.threads)),
        verdict(r.thread_scaling() >= scaling_target(r.threads)));
  else
    row(out, "thread scaling", "1 (one thread)");
  if (r.peak_rss_mb)
    row(out, "peak RSS, " + std::to_string(r.rss_birds) + " birds at " + r.rss_resolution,
        fmt("%.0f MB", *r.peak_rss_mb), fmt("< %.0f MB", kRssTargetMb),
        verdict(*r.peak_rss_mb < kRssTargetMb));
  else
    row(out, "peak RSS", "not measured (--no-rss)");
  if (r.flock_scale) print_flock_scale(*r.flock_scale, out);
}

std::string bench_json(const BenchResult& r) {
  const BenchMachine& m = r.machine;
  std::string j = "{\n";
  auto key = [&](const std::string& k, const std::string& v, bool last = false) {
    j += "  " + quoted(k) + ": " + v + (last ? "\n" : ",\n");
  };
  key("scene", quoted(r.scene));
  key("frame", std::to_string(r.frame));
  key("resolution", "[" + std::to_string(r.width) + ", " + std::to_string(r.height) + "]");
  key("spp", std::to_string(r.spp));
  key("threads", std::to_string(r.threads));
  key("clock", r.cpu_time ? "\"thread_cpu\"" : "\"wall\"");
  key("machine", "{\"cpu\": " + quoted(m.cpu) + ", \"cores\": " + std::to_string(m.cores) +
                     ", \"load_before\": " + num(m.load_before) + ", \"load_after\": " +
                     num(m.load_after) + ", \"embree\": " + quoted(m.embree) +
                     ", \"isa\": " + quoted(m.isa) + ", \"compiler\": " + quoted(m.compiler) + "}");
  key("embree_limit_mrays", num(r.limit.mrays));
  std::string kinds;
  for (const render::KindLimit& k : r.limit.kinds) {
    std::string methods;
    for (const render::MethodSpeed& s : k.methods)
      methods += (methods.empty() ? "" : ", ") + quoted(s.name) + ": " + num(s.mrays);
    kinds += std::string(kinds.empty() ? "" : ",\n") + "      " + quoted(k.kind) +
             ": {\"rays\": " + std::to_string(k.rays) +
             ", \"best\": " + quoted(k.methods.empty() ? "" : k.methods[k.best].name) +
             ", \"mrays\": {" + methods + "}}";
  }
  key("embree_limit", "{\n    \"samples_per_pixel\": " + std::to_string(r.limit.samples) +
                          ",\n    \"kinds\": {\n" + kinds + "\n    }\n  }");
  key("render_mrays", num(r.render_mrays()));
  key("render_efficiency", num(r.efficiency()));
  const std::optional<double> eff_avx2 = r.efficiency_avx2();
  key("render_efficiency_avx2", eff_avx2 ? num(*eff_avx2) : "null");
  key("avx2", eff_avx2 ? "{\"embree_limit_mrays\": " + num(*r.limit_avx2_mrays) +
                             ", \"render_mrays\": " + num(*r.render_avx2_mrays) + "}"
                       : "null");
  key("clip_frame_ratio", num(r.clip_frame_ratio()));
  key("clip", "{\"frames\": " + std::to_string(r.clip_frames) +
                  ", \"wall_ms\": " + num(r.clip_wall_seconds * 1e3) +
                  ", \"render_ms\": " + num(r.clip_render_seconds * 1e3) + "}");
  key("frame_ms", num(r.frame_seconds * 1e3));
  key("integrate_ms", num(r.integrate_seconds * 1e3));
  key("write_ms", num(r.write_seconds * 1e3));
  std::string update =
      "{\"scene\": " + num(r.update_seconds * 1e3) + ", \"frame_share\": " + num(r.update_share());
  for (const auto& [n, s] : r.flock_update_seconds)
    update += ", " + quoted(std::to_string(n)) + ": " + num(s * 1e3);
  key("update_ms", update + "}");
  key("flock_scene", quoted(r.flock_scene));
  key("motion_bird_frames_per_s", num(r.motion_poses_per_second));
  key("motion_scalar_bird_frames_per_s", num(r.motion_scalar_poses_per_second));
  key("motion_simd", quoted(r.motion_simd));
  key("thread_scaling", num(r.thread_scaling()));
  key("frame_ms_1_thread", num(r.frame_seconds_1 * 1e3));
  key("peak_rss_mb", r.peak_rss_mb ? num(*r.peak_rss_mb) : "null");
  key("peak_rss", r.peak_rss_mb ? "{\"birds\": " + std::to_string(r.rss_birds) +
                                      ", \"resolution\": " + quoted(r.rss_resolution) +
                                      ", \"command\": " + quoted(r.rss_command) + "}"
                                : "null");
  if (r.flock_scale) j += flock_scale_json(*r.flock_scale);
  const std::optional<double> big = flock_update_ms(r, kFlockTargetBirds);
  std::string targets =
      "{\"render_efficiency\": " +
      std::string(r.efficiency() >= kEfficiencyTarget ? "true" : "false") +
      ", \"update_frame_share\": " + (r.update_share() <= kUpdateShareTarget ? "true" : "false") +
      ", \"update_1000_birds\": " +
      (big ? (*big <= kFlockUpdateTargetMs ? "true" : "false") : "null") +
      ", \"motion\": " + (r.motion_poses_per_second >= kMotionTarget ? "true" : "false") +
      ", \"thread_scaling\": " +
      (r.threads > 1 ? (r.thread_scaling() >= scaling_target(r.threads) ? "true" : "false")
                     : "null") +
      ", \"render_efficiency_avx2\": " +
      (eff_avx2 ? (*eff_avx2 >= kEfficiencyTarget ? "true" : "false") : "null") +
      ", \"clip_frame_ratio\": " +
      (r.clip_frame_ratio() <= kClipFrameRatioTarget ? "true" : "false") + ", \"peak_rss\": " +
      (r.peak_rss_mb ? (*r.peak_rss_mb < kRssTargetMb ? "true" : "false") : "null") + "}";
  key("targets_met", targets, true);
  return j + "}\n";
}

}  // namespace wingbeat::app
