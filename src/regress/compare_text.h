// What `wingbeat compare` prints: for two images idiff's block of numbers,
// for sequences one line per frame and a summary.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "regress/compare_run.h"

namespace wingbeat::image {

// "%g", with "inf" and "nan" spelled the same on every platform.
std::string compare_number(double v);

// Two images, as idiff prints them: mean, RMS, PSNR, max error and where,
// pixels over each threshold, the reason, then PASS, WARNING or FAILURE
// (idiff prints FAILURE for a mismatch and an unreadable file too; the exit
// code tells them apart).
std::string single_text(const CompareRun& run);

// Sequences: the heading and column names, one line per frame, and the
// summary that ends with the verdict.
std::string sequence_header(const CompareRequest& request);
std::string frame_line(const FrameResult& frame, const CompareThresholds& t);
std::string sequence_summary(const CompareRun& run);

// The frames of a run counted by verdict (indexed by int(Verdict)), and the
// frames on one side only as a list "3, 7", a frame without a number written
// `unnumbered`: what the text summary and the JSON both report.
struct FrameTally {
  std::size_t counts[5] = {};
  std::string only_a, only_b;
};
FrameTally tally_frames(const CompareRun& run, std::string_view unnumbered);

// "24 frames: 20 pass, 1 warning, 3 failing (frame 13 only in A)": also the
// report's headline.
std::string frame_counts(const CompareRun& run);

// A frame's status in a word: PASS, WARN, FAIL, MISMATCH, UNREADABLE, or
// MISSING for a frame on one side only.
const char* frame_word(const FrameResult& frame);

// The final word: PASS, WARNING or FAILURE.
const char* verdict_word(Verdict v);

}  // namespace wingbeat::image
