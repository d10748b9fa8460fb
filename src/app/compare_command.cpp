#include "app/compare_command.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include "app/cli_error.h"
#include "app/subcommand.h"
#include "frames/atomic_file.h"
#include "frames/frame_pattern.h"
#include "frames/frame_reader.h"
#include "regress/compare_json.h"
#include "regress/compare_run.h"
#include "regress/compare_text.h"

namespace wingbeat::app {
namespace {

// idiff's exit code for "could not find or open input files, etc."; also
// ours for an output (--diff, --json, --report) that cannot be written, so
// that no I/O trouble can pass for a warning (1) or a verdict (2, 3).
constexpr int kFileError = int(image::Verdict::Unreadable);

struct CompareArgs {
  std::string a, b;
  image::CompareThresholds t;
  std::optional<std::string> diff, json, report;
  std::string diff_style = "heat";
  std::optional<float> diff_scale;
  bool quiet = false;
};

void check_threshold(const char* flag, float v) {
  if (std::isnan(v) || v < 0)
    throw UsageError(std::string(flag) + ": expected a number >= 0, got " +
                     image::compare_number(v));
}

void check_percent(const char* flag, float v) {
  if (std::isnan(v) || v < 0 || v > 100)
    throw UsageError(std::string(flag) + ": expected a percentage 0-100, got " +
                     image::compare_number(v));
}

void check(const CompareArgs& args) {
  const image::CompareThresholds& t = args.t;
  check_threshold("--fail", t.fail);
  check_threshold("--failrelative", t.fail_relative);
  check_threshold("--hardfail", t.hard_fail);
  check_threshold("--warn", t.warn);
  check_threshold("--warnrelative", t.warn_relative);
  check_threshold("--hardwarn", t.hard_warn);
  check_percent("--failpercent", t.fail_percent);
  check_percent("--warnpercent", t.warn_percent);
  if (t.allow_failures < 0)
    throw UsageError("--allowfailures: expected a count >= 0, got " +
                     std::to_string(t.allow_failures));
  if (args.diff && !image::output_format(*args.diff))
    throw UsageError("--diff: unknown image format '" + *args.diff +
                     "' (use .png, .exr, .tif or .jpg)");
  if (args.diff_scale && !(std::isfinite(*args.diff_scale) && *args.diff_scale > 0))
    throw UsageError("--diff-scale: expected a number > 0, got " +
                     image::compare_number(*args.diff_scale));
}

int run_compare(const CompareArgs& args) {
  check(args);
  image::CompareRequest rq;
  rq.a = args.a;
  rq.b = args.b;
  rq.thresholds = args.t;
  rq.diff = args.diff;
  rq.diff_options.style = args.diff_style == "abs" ? image::DiffStyle::Abs : image::DiffStyle::Heat;
  rq.diff_options.scale = args.diff_scale;
  rq.report_dir = args.report;
  try {
    rq.pairs = image::match_inputs(args.a, args.b);
    rq.sequence = rq.pairs.size() != 1 || rq.pairs.front().frame.has_value();
  } catch (const image::CompareInputError& e) {
    throw UsageError(e.what());
  } catch (const image::ReadError& e) {
    std::fprintf(stderr, "wingbeat: error: %s\n", e.what());
    return kFileError;
  }

  const bool talk = !args.quiet;
  // `--json -`: the JSON alone on stdout, for a pipe; the text goes to stderr.
  const bool json_to_stdout = args.json && *args.json == "-";
  FILE* text_out = json_to_stdout ? stderr : stdout;
  if (talk && rq.sequence) std::fputs(image::sequence_header(rq).c_str(), text_out);
  image::CompareRun run;
  try {
    run = image::run_comparison(rq, [&](const image::FrameResult& f) {
      if (!talk || !rq.sequence) return;
      std::fputs(image::frame_line(f, rq.thresholds).c_str(), text_out);
      std::fflush(text_out);
    });
    if (json_to_stdout) {
      std::fputs(image::comparison_json(run).c_str(), stdout);
    } else if (args.json) {
      const std::string text = image::comparison_json(run);
      image::write_file_atomically(
          *args.json, std::span(reinterpret_cast<const unsigned char*>(text.data()), text.size()));
    }
  } catch (const std::exception& e) {  // WriteError, or OIIO failing on a file it opened
    std::fprintf(stderr, "wingbeat: error: %s\n", e.what());
    return kFileError;
  }
  const image::Verdict verdict = run.verdict();
  if (talk)
    std::fputs((rq.sequence ? image::sequence_summary(run) : image::single_text(run)).c_str(),
               text_out);
  else
    std::fprintf(text_out, "%s\n", image::verdict_word(verdict));
  return int(verdict);
}

}  // namespace

std::function<int()> add_compare_command(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "compare images or frame sequences against a reference, with idiff's thresholds; exit 0 "
      "pass, 1 warning, 2 failure (or bad arguments), 3 size or channel mismatch, 4 a file that "
      "cannot be read or written");
  cmd->add_option("reference", args->a,
                  "A: the reference image, or a frame pattern (ref/frame.####.png) or folder")
      ->required();
  cmd->add_option("result", args->b, "B: the image or sequence to check, matched by frame number")
      ->required();
  image::CompareThresholds& t = args->t;
  cmd->add_option("--fail", t.fail, "a pixel fails when a channel differs by more")
      ->capture_default_str();
  cmd->add_option("--failrelative", t.fail_relative,
                  "…and by more than this fraction of the two values' mean (0: off)")
      ->capture_default_str();
  cmd->add_option("--failpercent", t.fail_percent, "failure when more % of pixels fail")
      ->capture_default_str();
  cmd->add_option("--hardfail", t.hard_fail, "failure when any one value differs by more")
      ->capture_default_str();
  cmd->add_option("--allowfailures", t.allow_failures,
                  "this many pixels may fail by any amount and still pass")
      ->capture_default_str();
  cmd->add_option("--warn", t.warn, "a pixel warns when a channel differs by more")
      ->capture_default_str();
  cmd->add_option("--warnrelative", t.warn_relative, "as --failrelative, for warnings")
      ->capture_default_str();
  cmd->add_option("--warnpercent", t.warn_percent, "warning when more % of pixels warn")
      ->capture_default_str();
  cmd->add_option("--hardwarn", t.hard_warn, "warning when any one value differs by more")
      ->capture_default_str();
  cmd->add_option("--diff", args->diff,
                  "write a difference image where A and B differ at all (a frame pattern for "
                  "sequences)");
  cmd->add_option("--diff-style", args->diff_style,
                  "heat: where and how much, over a dim copy of A; abs: |A-B| in colour")
      ->check(CLI::IsMember({"heat", "abs"}))
      ->capture_default_str();
  cmd->add_option("--diff-scale", args->diff_scale,
                  "abs style: multiply |A-B| by this (default: the largest difference is white)");
  cmd->add_option(
      "--json", args->json,
      "write every number and verdict as JSON to FILE ('-': stdout, the text to stderr)");
  cmd->add_option("--report", args->report,
                  "write DIR/index.html: each frame that did not pass as reference, result and "
                  "difference, side by side");
  cmd->add_flag("-q,--quiet", args->quiet, "print only PASS, WARNING or FAILURE");
  return run_if_given(cmd, args, run_compare);
}

}  // namespace wingbeat::app
