// One `wingbeat compare` run: every pair compared in turn, difference images
// and report pictures written as it goes, the verdicts collected.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "regress/compare.h"
#include "regress/compare_diff.h"
#include "regress/compare_sequence.h"

namespace wingbeat::image {

struct FrameResult {
  ComparePair pair;
  Comparison comparison;  // pixel_error is dropped once the pictures are made
  std::string diff_path;  // the difference image written, or empty
};

struct CompareRequest {
  std::string a, b;  // as given: the reference (A) and the result (B)
  std::vector<ComparePair> pairs;
  bool sequence = false;
  CompareThresholds thresholds;
  std::optional<std::string> diff;  // a file, or for sequences a frame pattern
  DiffOptions diff_options;
  std::optional<std::string> report_dir;
};

struct CompareRun {
  CompareRequest request;
  std::vector<FrameResult> frames;
  std::string report_path;  // the report's index.html, when one was asked for
  // The worst frame's verdict: the exit code.
  Verdict verdict() const;
};

// Compares the pairs in order, calling `on_frame` after each. A pair with a
// side missing is a failure; an unreadable file or a mismatch is that
// frame's verdict and the run goes on. Failing to write a difference image
// or the report throws WriteError.
CompareRun run_comparison(const CompareRequest& request,
                          const std::function<void(const FrameResult&)>& on_frame = {});

// Where the difference image of `frame` goes: the pattern expanded for a
// sequence (".####" added before the extension if it has no placeholder),
// the path as given for one image.
std::string diff_path_for(const std::string& diff, const std::optional<int>& frame);

}  // namespace wingbeat::image
