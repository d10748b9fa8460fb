#include "regress/compare_run.h"

#include <memory>

#include "frames/frame_pattern.h"
#include "frames/frame_reader.h"
#include "regress/compare_display.h"
#include "regress/compare_report.h"

namespace wingbeat::image {
namespace {

std::optional<StoredImage> read_side(const std::string& path, std::string& error) {
  try {
    return read_stored_image(path);
  } catch (const ReadError& e) {
    if (error.empty()) error = e.what();
    return std::nullopt;
  }
}

}  // namespace

Verdict CompareRun::verdict() const {
  Verdict v = Verdict::Pass;
  for (const FrameResult& f : frames) v = worse(v, f.comparison.verdict);
  return v;
}

std::string diff_path_for(const std::string& diff, const std::optional<int>& frame) {
  return frame ? expand_pattern(with_frame_placeholder(diff), *frame) : diff;
}

CompareRun run_comparison(const CompareRequest& request,
                          const std::function<void(const FrameResult&)>& on_frame) {
  CompareRun run;
  run.request = request;
  std::unique_ptr<CompareReport> report;
  if (request.report_dir) report = std::make_unique<CompareReport>(*request.report_dir);

  for (const ComparePair& pair : request.pairs) {
    FrameResult r;
    r.pair = pair;
    Comparison& c = r.comparison;
    std::optional<StoredImage> a, b;
    if (pair.a.empty() || pair.b.empty()) {
      c.verdict = Verdict::Failure;
      c.reason =
          pair.a.empty() ? "only in B (result): " + pair.b : "only in A (reference): " + pair.a;
      std::string ignored;  // the report shows the side there is, if it reads
      if (report && !pair.a.empty()) a = read_side(pair.a, ignored);
      if (report && !pair.b.empty()) b = read_side(pair.b, ignored);
    } else {
      std::string error;
      a = read_side(pair.a, error);
      b = read_side(pair.b, error);
      if (!a || !b) {
        c.verdict = Verdict::Unreadable;
        c.reason = error;
      } else {
        c = compare_images(*a, *b, request.thresholds);
      }
    }
    // A difference image only where something differs, as idiff's -od.
    std::unique_ptr<Canvas> difference;
    const bool differs = c.stats && c.stats->max_error != 0;
    if (differs && (request.diff || (report && c.verdict != Verdict::Pass)))
      difference = difference_canvas(*a, *b, c, request.diff_options);
    if (differs && request.diff) {
      r.diff_path = diff_path_for(*request.diff, pair.frame);
      write_canvas(r.diff_path, *difference);
    }
    if (report && c.verdict != Verdict::Pass)
      report->add(r, a ? &*a : nullptr, b ? &*b : nullptr, difference.get());
    c.pixel_error.clear();
    c.pixel_error.shrink_to_fit();
    if (on_frame) on_frame(r);
    run.frames.push_back(std::move(r));
  }
  if (report) run.report_path = report->finish(run);
  return run;
}

}  // namespace wingbeat::image
