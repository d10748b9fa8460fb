#include "regress/compare_json.h"

#include <cmath>
#include <cstdio>

#include "regress/compare_text.h"
#include "util/json_text.h"

namespace wingbeat::image {
namespace {

std::string quoted(const std::string& s) {
  return json_string(s);
}

std::string num(double v) {
  return json_number(v, 9);
}

// Thresholds and pixel values are floats: printed to a float's precision,
// 0.004 rather than 0.00400000019.
std::string num(float v) {
  return json_number(double(v), 7);
}

std::string path_or_null(const std::string& p) {
  return p.empty() ? "null" : quoted(p);
}

std::string list(const std::vector<std::string>& names) {
  std::string out = "[";
  for (const std::string& n : names) out += (out.size() > 1 ? ", " : "") + quoted(n);
  return out + "]";
}

std::string floats(const std::vector<float>& v) {
  std::string out = "[";
  for (float x : v) out += (out.size() > 1 ? ", " : "") + num(x);
  return out + "]";
}

std::string frame_json(const FrameResult& f) {
  const Comparison& c = f.comparison;
  std::string j = "    {\"frame\": " + (f.pair.frame ? std::to_string(*f.pair.frame) : "null");
  j += ", \"reference\": " + path_or_null(f.pair.a) + ", \"result\": " + path_or_null(f.pair.b);
  j += std::string(", \"verdict\": \"") + verdict_name(c.verdict) +
       "\", \"exit_code\": " + std::to_string(int(c.verdict));
  j += ", \"reason\": " + (c.reason.empty() ? "null" : quoted(c.reason));
  if (const auto& s = c.stats) {
    j += ",\n     \"width\": " + std::to_string(s->width) +
         ", \"height\": " + std::to_string(s->height) + ", \"channels\": " + list(s->channels);
    j += ", \"pixels\": " + std::to_string(s->pixels());
    j += ",\n     \"mean_error\": " + num(s->mean_error) + ", \"rms_error\": " + num(s->rms_error) +
         ", \"psnr\": " + num(s->psnr) + ", \"max_error\": " + num(s->max_error);
    j += ", \"max_at\": {\"x\": " + std::to_string(s->max_x) +
         ", \"y\": " + std::to_string(s->max_y) + ", \"channel\": " + quoted(s->max_channel) +
         ", \"reference\": " + floats(s->a_at_max) + ", \"result\": " + floats(s->b_at_max) + "}";
    j += ",\n     \"over_warn\": " + std::to_string(s->over_warn) +
         ", \"over_fail\": " + std::to_string(s->over_fail) +
         ", \"over_hardwarn\": " + std::to_string(s->over_hard_warn) +
         ", \"over_hardfail\": " + std::to_string(s->over_hard_fail) +
         ", \"nonfinite\": " + std::to_string(s->nonfinite);
  }
  j += ", \"diff\": " + path_or_null(f.diff_path) + "}";
  return j;
}

}  // namespace

std::string comparison_json(const CompareRun& run) {
  const CompareRequest& rq = run.request;
  const CompareThresholds& t = rq.thresholds;
  const Verdict v = run.verdict();
  std::string j = "{\n  \"reference\": " + quoted(rq.a) + ",\n  \"result\": " + quoted(rq.b);
  j += std::string(",\n  \"verdict\": \"") + verdict_word(v) +
       "\",\n  \"exit_code\": " + std::to_string(int(v));
  j += ",\n  \"sequence\": " + std::string(rq.sequence ? "true" : "false");
  j += ",\n  \"thresholds\": {\"fail\": " + num(t.fail) +
       ", \"failrelative\": " + num(t.fail_relative) + ", \"failpercent\": " + num(t.fail_percent) +
       ", \"hardfail\": " + num(t.hard_fail) +
       ", \"allowfailures\": " + std::to_string(t.allow_failures) + ", \"warn\": " + num(t.warn) +
       ", \"warnrelative\": " + num(t.warn_relative) + ", \"warnpercent\": " + num(t.warn_percent) +
       ", \"hardwarn\": " + num(t.hard_warn) + "}";
  const FrameTally tally = tally_frames(run, "null");
  const auto& counts = tally.counts;
  const std::string &only_a = tally.only_a, &only_b = tally.only_b;
  j += ",\n  \"summary\": {\"frames\": " + std::to_string(run.frames.size()) +
       ", \"pass\": " + std::to_string(counts[0]) + ", \"warning\": " + std::to_string(counts[1]) +
       ", \"failure\": " + std::to_string(counts[2]) +
       ", \"mismatch\": " + std::to_string(counts[3]) +
       ", \"unreadable\": " + std::to_string(counts[4]) + ", \"only_in_reference\": [" + only_a +
       "], \"only_in_result\": [" + only_b + "]}";
  j += ",\n  \"report\": " + path_or_null(run.report_path);
  j += ",\n  \"frames\": [\n";
  for (std::size_t i = 0; i < run.frames.size(); ++i)
    j += frame_json(run.frames[i]) + (i + 1 < run.frames.size() ? ",\n" : "\n");
  return j + "  ]\n}\n";
}

}  // namespace wingbeat::image
