// Comparing two images the way OpenImageIO's idiff does, with the checks
// idiff leaves out: a different size or channel set is a mismatch, always,
// and a NaN or infinity in one image only is a failure, always.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "regress/compare_image.h"

namespace wingbeat::image {

// idiff's options, with idiff's defaults (OpenImageIO 2.4 `idiff --help`). A
// pixel is "over" a threshold when any channel's absolute difference exceeds
// it (and, when the relative threshold is nonzero, also exceeds that fraction
// of the mean of the two values).
struct CompareThresholds {
  static constexpr float kInf = std::numeric_limits<float>::infinity();
  float fail = 1e-6f;
  float fail_relative = 0;
  float fail_percent = 0;  // of all pixels, 0-100
  float hard_fail = kInf;  // any one value this far off fails
  long long allow_failures = 0;
  float warn = 1e-6f;
  float warn_relative = 0;
  float warn_percent = 0;
  float hard_warn = kInf;
};

// Ordered from best to worst; the value is idiff's exit code, and ours.
enum class Verdict { Pass = 0, Warning = 1, Failure = 2, Mismatch = 3, Unreadable = 4 };

// "PASS", "WARNING", "FAILURE", "MISMATCH", "UNREADABLE".
// How each verdict is written, in one table: its full name (per image, in
// text and JSON), its word in a sequence's frame list, the word for a whole
// run (a mismatch or an unreadable file fails the run), the HTML CSS class.
struct VerdictNames {
  const char *name, *frame_word, *run_word, *css_class;
};
const VerdictNames& verdict_names(Verdict v);
inline const char* verdict_name(Verdict v) {
  return verdict_names(v).name;
}
inline Verdict worse(Verdict a, Verdict b) {
  return a > b ? a : b;
}

struct CompareStats {
  int width = 0, height = 0;
  std::vector<std::string> channels;  // A's order; B's values are compared in it
  // ImageBufAlgo::compare's numbers, over every channel of every pixel.
  double mean_error = 0, rms_error = 0, psnr = 0, max_error = 0;
  int max_x = 0, max_y = 0;
  std::string max_channel;
  std::vector<float> a_at_max, b_at_max;  // the pixel where the error is largest
  // Pixels with at least one channel over each threshold.
  std::size_t over_warn = 0, over_fail = 0, over_hard_warn = 0, over_hard_fail = 0;
  std::size_t nonfinite = 0;  // NaN or infinite in one image and not the other
  std::size_t pixels() const { return std::size_t(width) * std::size_t(height); }
};

struct Comparison {
  Verdict verdict = Verdict::Pass;
  std::string reason;                 // why the verdict is not a pass, in words
  std::optional<CompareStats> stats;  // absent for a mismatch or an unreadable file
  // Per pixel, the largest absolute difference over the channels (+inf where
  // a NaN or infinity is in one image only): what the difference images show.
  std::vector<float> pixel_error;
};

// Why A and B cannot be compared pixel for pixel (width, height, data window
// origin, or the set of channel names), or nullopt when they can.
std::optional<std::string> layout_mismatch(const StoredImage& a, const StoredImage& b);

// B's pixels with its channels in A's order, found by name (OIIO may order
// EXR channels differently from how they were written): B's own buffer when
// the order is already A's, else a reordered copy kept in `storage`. A and B
// must not mismatch.
const OIIO::ImageBuf& in_channel_order(const StoredImage& b, const std::vector<std::string>& order,
                                       OIIO::ImageBuf& storage);

// The verdict from the statistics, as idiff decides it, with one deliberate
// difference: idiff 2.4 skips the warning test whenever no pixel fails (so
// `--fail 0.1 --warn 0.001` never warns); here warnings are always tested.
Verdict decide(const CompareStats& stats, const CompareThresholds& t, std::string& reason);

Comparison compare_images(const StoredImage& a, const StoredImage& b, const CompareThresholds& t);

}  // namespace wingbeat::image
