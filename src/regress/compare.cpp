#include "regress/compare.h"

#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <stdexcept>

#include "util/format.h"

namespace wingbeat::image {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ",") + n;
  return s.empty() ? "(none)" : s;
}

std::string number(double v) {
  return util::format("%g", v);
}

std::string pixels_text(std::size_t count, std::size_t total) {
  char percent[32];
  std::snprintf(percent, sizeof percent, "%.3g%%)",
                100.0 * double(count) / double(std::max<std::size_t>(total, 1)));
  return std::to_string(count) + (count == 1 ? " pixel (" : " pixels (") + percent;
}

bool has_duplicates(std::vector<std::string> names) {
  std::sort(names.begin(), names.end());
  return std::adjacent_find(names.begin(), names.end()) != names.end();
}

// NaN matches NaN and an infinity the same infinity, as in
// ImageBufAlgo::compare; anything else non-finite is a difference no
// threshold can allow.
bool nonfinite_mismatch(float a, float b) {
  if (std::isfinite(a) && std::isfinite(b)) return false;
  return !(std::isnan(a) && std::isnan(b)) && !(a == b);
}

// What ImageBufAlgo::compare does not report: a count of pixels over the
// hard thresholds, the non-finite mismatches it only notes as an infinite
// maximum, and the per-pixel error map.
void per_pixel_pass(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b, const CompareThresholds& t,
                    CompareStats& stats, std::vector<float>& pixel_error) {
  const auto* pa = static_cast<const float*>(a.localpixels());
  const auto* pb = static_cast<const float*>(b.localpixels());
  const std::size_t nc = std::size_t(a.nchannels());
  const std::size_t n = stats.pixels();
  pixel_error.assign(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    float e = 0;
    bool nonfinite = false;
    for (std::size_t c = 0; c < nc; ++c) {
      const float av = pa[i * nc + c], bv = pb[i * nc + c];
      if (nonfinite_mismatch(av, bv)) {
        nonfinite = true;
      } else if (std::isfinite(av) && std::isfinite(bv)) {
        e = std::max(e, std::abs(av - bv));
      }
    }
    if (nonfinite) {
      e = std::numeric_limits<float>::infinity();
      ++stats.nonfinite;
    }
    pixel_error[i] = e;
    stats.over_hard_warn += e > t.hard_warn;
    stats.over_hard_fail += e > t.hard_fail;
  }
}

}  // namespace

const VerdictNames& verdict_names(Verdict v) {
  // Indexed by the enum's value (Pass = 0 … Unreadable = 4).
  static constexpr VerdictNames kNames[] = {
      {"PASS", "PASS", "PASS", "pass"},
      {"WARNING", "WARN", "WARNING", "warn"},
      {"FAILURE", "FAIL", "FAILURE", "fail"},
      {"MISMATCH", "MISMATCH", "FAILURE", "fail"},
      {"UNREADABLE", "UNREADABLE", "FAILURE", "fail"},
  };
  static constexpr VerdictNames kUnknown = {"?", "?", "FAILURE", "fail"};
  const auto i = static_cast<unsigned>(v);
  return i < std::size(kNames) ? kNames[i] : kUnknown;
}

std::optional<std::string> layout_mismatch(const StoredImage& a, const StoredImage& b) {
  if (a.width() != b.width() || a.height() != b.height())
    return "size " + std::to_string(a.width()) + "x" + std::to_string(a.height()) + " vs " +
           std::to_string(b.width()) + "x" + std::to_string(b.height());
  if (a.x != b.x || a.y != b.y)
    return "data window origin (" + std::to_string(a.x) + ", " + std::to_string(a.y) + ") vs (" +
           std::to_string(b.x) + ", " + std::to_string(b.y) + ")";
  if (a.channels == b.channels) return std::nullopt;
  std::vector<std::string> sa = a.channels, sb = b.channels;
  std::sort(sa.begin(), sa.end());
  std::sort(sb.begin(), sb.end());
  // Duplicate names cannot be paired by name; only the same order would do.
  if (sa != sb || has_duplicates(sa))
    return "channels " + joined(a.channels) + " vs " + joined(b.channels);
  return std::nullopt;
}

const OIIO::ImageBuf& in_channel_order(const StoredImage& b, const std::vector<std::string>& order,
                                       OIIO::ImageBuf& storage) {
  if (b.channels == order) return b.pixels;
  std::vector<int> index;
  for (const std::string& name : order) {
    const auto it = std::find(b.channels.begin(), b.channels.end(), name);
    if (it == b.channels.end()) throw std::logic_error("in_channel_order: no channel " + name);
    index.push_back(int(it - b.channels.begin()));
  }
  if (!OIIO::ImageBufAlgo::channels(storage, b.pixels, int(order.size()), index, {}, order))
    throw std::runtime_error("cannot reorder the channels of " + b.path + ": " +
                             storage.geterror());
  return storage;
}

Verdict decide(const CompareStats& s, const CompareThresholds& t, std::string& reason) {
  const std::size_t n = std::max<std::size_t>(s.pixels(), 1);
  const auto allowed = [&](float percent) { return double(percent) / 100.0 * double(n); };
  const std::size_t allow = std::size_t(std::max(0LL, t.allow_failures));
  const auto allowance = [&] {
    return t.allow_failures > 0 ? " and --allowfailures " + std::to_string(t.allow_failures) : "";
  };
  if (s.nonfinite > 0) {
    reason = pixels_text(s.nonfinite, n) + " NaN or infinite in one image only";
    return Verdict::Failure;
  }
  // --allowfailures lets that many pixels be off by any amount (idiff).
  const bool within_allowance = s.over_fail <= allow && s.over_hard_fail <= allow;
  if (!within_allowance && double(s.over_fail) > allowed(t.fail_percent)) {
    reason = pixels_text(s.over_fail, n) + " over --fail " + number(t.fail) +
             ", more than --failpercent " + number(t.fail_percent) + allowance();
    return Verdict::Failure;
  }
  if (!within_allowance && s.over_hard_fail > 0) {
    reason = "max error " + number(s.max_error) + " over --hardfail " + number(t.hard_fail) + " (" +
             pixels_text(s.over_hard_fail, n) + ")";
    return Verdict::Failure;
  }
  if (double(s.over_warn) > allowed(t.warn_percent)) {
    reason = pixels_text(s.over_warn, n) + " over --warn " + number(t.warn) +
             ", more than --warnpercent " + number(t.warn_percent);
    return Verdict::Warning;
  }
  if (s.over_hard_warn > 0) {
    reason = "max error " + number(s.max_error) + " over --hardwarn " + number(t.hard_warn);
    return Verdict::Warning;
  }
  reason.clear();
  return Verdict::Pass;
}

Comparison compare_images(const StoredImage& a, const StoredImage& b, const CompareThresholds& t) {
  Comparison result;
  if (auto why = layout_mismatch(a, b)) {
    result.verdict = Verdict::Mismatch;
    result.reason = *why;
    return result;
  }
  OIIO::ImageBuf reordered;
  const OIIO::ImageBuf& bb = in_channel_order(b, a.channels, reordered);
  const auto cr =
      OIIO::ImageBufAlgo::compare(a.pixels, bb, t.fail, t.warn, t.fail_relative, t.warn_relative);
  // cr.error is also set when any pixel fails (OIIO 2.4 returns "no
  // failures" as success); only an error recorded on A is a real one.
  if (cr.error && a.pixels.has_error())
    throw std::runtime_error("cannot compare " + a.path + " and " + b.path + ": " +
                             a.pixels.geterror());
  CompareStats s;
  s.width = a.width();
  s.height = a.height();
  s.channels = a.channels;
  s.mean_error = cr.meanerror;
  s.rms_error = cr.rms_error;
  s.psnr = cr.PSNR;
  s.max_error = cr.maxerror;
  s.max_x = cr.maxx;
  s.max_y = cr.maxy;
  if (cr.maxc >= 0 && cr.maxc < int(a.channels.size())) s.max_channel = a.channels[cr.maxc];
  s.a_at_max.resize(a.channels.size());
  s.b_at_max.resize(a.channels.size());
  a.pixels.getpixel(cr.maxx, cr.maxy, s.a_at_max.data(), int(s.a_at_max.size()));
  bb.getpixel(cr.maxx, cr.maxy, s.b_at_max.data(), int(s.b_at_max.size()));
  s.over_warn = cr.nwarn;
  s.over_fail = cr.nfail;
  per_pixel_pass(a.pixels, bb, t, s, result.pixel_error);
  result.verdict = decide(s, t, result.reason);
  result.stats = std::move(s);
  return result;
}

}  // namespace wingbeat::image
