#include "regress/compare_text.h"

#include <cmath>
#include <cstdio>

#include "util/format.h"

namespace wingbeat::image {
namespace {

using util::format;

std::string over_line(std::size_t count, std::size_t total, double threshold, const char* flag) {
  // Percent to three digits, as idiff prints it.
  return format("  %zu pixels (%.3g%%) over %s (%s)\n", count,
                100.0 * double(count) / double(total ? total : 1),
                compare_number(threshold).c_str(), flag);
}

std::string values(const std::vector<float>& v) {
  std::string s;
  for (float x : v) s += (s.empty() ? "" : ", ") + compare_number(x);
  return s;
}

std::string max_text(const CompareStats& s) {
  std::string text = compare_number(s.max_error);
  if (s.max_error != 0) text += format(" @ (%d, %d, %s)", s.max_x, s.max_y, s.max_channel.c_str());
  return text;
}

}  // namespace

const char* frame_word(const FrameResult& f) {
  if (f.pair.a.empty() || f.pair.b.empty()) return "MISSING";
  return verdict_names(f.comparison.verdict).frame_word;
}

std::string compare_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return format("%g", v);
}

const char* verdict_word(Verdict v) {
  return verdict_names(v).run_word;
}

std::string single_text(const CompareRun& run) {
  const FrameResult& f = run.frames.front();
  const CompareThresholds& t = run.request.thresholds;
  std::string out = format("Comparing \"%s\" and \"%s\"\n", f.pair.a.c_str(), f.pair.b.c_str());
  if (const auto& s = f.comparison.stats) {
    out += "  Mean error = " + compare_number(s->mean_error) + "\n";
    out += "  RMS error = " + compare_number(s->rms_error) + "\n";
    out += "  Peak SNR = " + compare_number(s->psnr) + "\n";
    out += "  Max error  = " + max_text(*s);
    if (s->max_error != 0)
      out += "  values are " + values(s->a_at_max) + " vs " + values(s->b_at_max);
    out += "\n";
    const std::size_t n = s->pixels();
    out += over_line(s->over_warn, n, t.warn, "--warn");
    out += over_line(s->over_fail, n, t.fail, "--fail");
    if (std::isfinite(t.hard_warn))
      out += over_line(s->over_hard_warn, n, t.hard_warn, "--hardwarn");
    if (std::isfinite(t.hard_fail))
      out += over_line(s->over_hard_fail, n, t.hard_fail, "--hardfail");
    if (s->nonfinite)
      out += format("  %zu pixels NaN or infinite in one image only\n", s->nonfinite);
  }
  if (!f.comparison.reason.empty()) out += "  " + f.comparison.reason + "\n";
  if (!f.diff_path.empty()) out += "  difference image: " + f.diff_path + "\n";
  if (!run.report_path.empty()) out += "  report: " + run.report_path + "\n";
  out += std::string(verdict_word(run.verdict())) + "\n";
  return out;
}

std::string sequence_header(const CompareRequest& r) {
  std::string out = format("Comparing \"%s\" and \"%s\": %zu %s\n", r.a.c_str(), r.b.c_str(),
                           r.pairs.size(), r.pairs.size() == 1 ? "frame" : "frames");
  out += format("%6s  %-10s %11s %11s %8s  %-28s %8s %8s", "frame", "verdict", "mean", "RMS",
                "PSNR", "max error @ (x, y, channel)", ">warn", ">fail");
  if (std::isfinite(r.thresholds.hard_fail)) out += format(" %9s", ">hardfail");
  return out + "\n";
}

std::string frame_line(const FrameResult& f, const CompareThresholds& t) {
  const std::string frame = f.pair.frame ? std::to_string(*f.pair.frame) : "-";
  const auto& s = f.comparison.stats;
  if (!s)
    return format("%6s  %-10s %s\n", frame.c_str(), frame_word(f), f.comparison.reason.c_str());
  std::string out =
      format("%6s  %-10s %11s %11s %8s  %-28s %8zu %8zu", frame.c_str(), frame_word(f),
             compare_number(s->mean_error).c_str(), compare_number(s->rms_error).c_str(),
             format("%.4g", s->psnr).c_str(), max_text(*s).c_str(), s->over_warn, s->over_fail);
  if (std::isfinite(t.hard_fail)) out += format(" %9zu", s->over_hard_fail);
  if (s->nonfinite) out += format("  (%zu NaN/Inf)", s->nonfinite);
  return out + "\n";
}

FrameTally tally_frames(const CompareRun& run, std::string_view unnumbered) {
  FrameTally t;
  for (const FrameResult& f : run.frames) {
    ++t.counts[int(f.comparison.verdict)];
    const std::string n = f.pair.frame ? std::to_string(*f.pair.frame) : std::string(unnumbered);
    if (f.pair.b.empty()) t.only_a += (t.only_a.empty() ? "" : ", ") + n;
    if (f.pair.a.empty()) t.only_b += (t.only_b.empty() ? "" : ", ") + n;
  }
  return t;
}

std::string frame_counts(const CompareRun& run) {
  const FrameTally tally = tally_frames(run, "?");
  const auto& counts = tally.counts;
  const std::string &only_a = tally.only_a, &only_b = tally.only_b;
  std::string out = format("%zu %s: %zu pass", run.frames.size(),
                           run.frames.size() == 1 ? "frame" : "frames", counts[0]);
  if (counts[1]) out += format(", %zu warning", counts[1]);
  if (counts[2]) out += format(", %zu failing", counts[2]);
  if (counts[3]) out += format(", %zu size or channel mismatch", counts[3]);
  if (counts[4]) out += format(", %zu unreadable", counts[4]);
  if (!only_a.empty()) out += "; only in A: " + only_a;
  if (!only_b.empty()) out += "; only in B: " + only_b;
  return out;
}

std::string sequence_summary(const CompareRun& run) {
  std::string out = "Summary: " + frame_counts(run);
  const FrameResult* worst = nullptr;
  for (const FrameResult& f : run.frames)
    if (f.comparison.stats &&
        (!worst || f.comparison.stats->max_error > worst->comparison.stats->max_error))
      worst = &f;
  if (worst && worst->comparison.stats->max_error > 0 && worst->pair.frame)
    out += format("; largest error %s in frame %d",
                  compare_number(worst->comparison.stats->max_error).c_str(), *worst->pair.frame);
  out += "\n";
  for (const FrameResult& f : run.frames)
    if (f.comparison.verdict >= Verdict::Failure && !f.comparison.reason.empty() &&
        f.comparison.stats)
      out += format("  frame %d: %s\n", f.pair.frame.value_or(0), f.comparison.reason.c_str());
  if (!run.report_path.empty()) out += "  report: " + run.report_path + "\n";
  return out + verdict_word(run.verdict()) + "\n";
}

}  // namespace wingbeat::image
