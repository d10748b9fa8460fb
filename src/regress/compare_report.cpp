#include "regress/compare_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "frames/atomic_file.h"
#include "frames/write_error.h"
#include "regress/compare_diff.h"
#include "regress/compare_display.h"
#include "regress/compare_run.h"
#include "regress/compare_text.h"
#include "util/html_text.h"

namespace fs = std::filesystem;

namespace wingbeat::image {
namespace {

constexpr const char* kPictureSuffixes[] = {"-reference.png", "-result.png", "-difference.png"};

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

const char* css_class(Verdict v) {
  return verdict_names(v).css_class;
}

std::string hex(const Rgb& c) {
  char buf[8];
  auto byte = [](float v) { return int(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c[0]), byte(c[1]), byte(c[2]));
  return buf;
}

// Small renders are blown up by whole pixels (shown sharp, not blurred) so
// that a one-pixel difference can be seen; large ones are shown 480 wide.
// One scale for all pictures of a frame, so that a mismatch shows its sizes.
double display_scale(int widest) {
  if (widest <= 0) return 1;
  if (widest >= 480) return 480.0 / widest;
  return std::max(1, 480 / widest);
}

std::string img(const std::string& src, int width, int height, double scale,
                const char* cls = nullptr) {
  std::string tag = "<img src=\"" + util::html_escape(src) + "\" width=\"" +
                    std::to_string(std::lround(width * scale)) + "\" height=\"" +
                    std::to_string(std::lround(height * scale)) + "\"";
  if (cls) tag += std::string(" class=\"") + cls + "\"";
  return tag + " alt=\"\">";
}

template <typename Picture>
std::string figure(const Picture& p, double scale, const std::string& caption) {
  if (p.src.empty())
    return "<figure class=\"absent\"><div>not available</div><figcaption>" + caption +
           "</figcaption></figure>\n";
  return "<figure><a href=\"" + util::html_escape(p.src) + "\">" +
         img(p.src, p.width, p.height, scale) + "</a><figcaption>" + caption +
         "</figcaption></figure>\n";
}

std::string legend(const DiffOptions& options) {
  if (options.style == DiffStyle::Abs)
    return options.scale
               ? "Difference: |A − B| of R, G, B times " + compare_number(*options.scale) +
                     "; magenta: NaN or infinite in one image only."
               : "Difference: |A − B| of R, G, B, scaled so that each frame's largest "
                 "difference is white; magenta: NaN or infinite in one image only.";
  std::string gradient;
  for (int i = 0; i <= 8; ++i) gradient += (i ? "," : "") + hex(heat_color(float(i) / 8.0f));
  return "Difference (heat map): <span class=\"ramp\" style=\"background:linear-gradient(to "
         "right," +
         gradient +
         ")\"></span> smallest to largest difference in the frame (square-root scale), over a dim "
         "grey copy of A; <span class=\"swatch\" style=\"background:#ff00ff\"></span> NaN or "
         "infinite in one image only; grey: identical.";
}

std::string stats_cells(const FrameResult& f) {
  const auto& s = f.comparison.stats;
  if (!s) return "<td colspan=\"6\"></td>";
  char at[64] = "";
  if (s->max_error != 0)
    std::snprintf(at, sizeof at, "(%d, %d, %s)", s->max_x, s->max_y, s->max_channel.c_str());
  return "<td>" + compare_number(s->mean_error) + "</td><td>" + compare_number(s->rms_error) +
         "</td><td>" + compare_number(s->psnr) + "</td><td>" + compare_number(s->max_error) + " " +
         util::html_escape(at) + "</td><td>" + std::to_string(s->over_warn) + "</td><td>" +
         std::to_string(s->over_fail) + "</td>";
}

constexpr const char* kStyle = R"(
body { font: 14px/1.45 system-ui, sans-serif; margin: 24px; background: #1d1f21; color: #ddd; }
h1 { font-size: 20px; margin: 0 0 8px; } h2 { font-size: 16px; margin: 0 0 6px; }
code { color: #fff; } a { color: #8cf; }
.pass { color: #7d7; } .warn { color: #eb4; } .fail { color: #f77; }
table { border-collapse: collapse; margin: 12px 0; }
th, td { padding: 2px 10px; text-align: right; border-bottom: 1px solid #333; white-space: nowrap; }
th { color: #999; font-weight: normal; } td.why { text-align: left; white-space: normal; }
section { background: #26282b; border-radius: 6px; padding: 12px 16px; margin: 18px 0; }
.images { display: flex; flex-wrap: wrap; gap: 14px; align-items: flex-start; }
figure { margin: 0; } figcaption { color: #aaa; font-size: 12px; margin-top: 4px; }
img { display: block; image-rendering: pixelated; background: #000; }
.absent div { width: 240px; height: 135px; display: flex; align-items: center;
  justify-content: center; background: #333; color: #888; }
.flip .alt { display: none; } .flip:hover .alt { display: block; } .flip:hover .main { display: none; }
.ramp { display: inline-block; width: 160px; height: 10px; vertical-align: middle; }
.swatch { display: inline-block; width: 10px; height: 10px; vertical-align: middle; }
.small { color: #999; font-size: 12px; }
)";

}  // namespace

std::string frame_key(const FrameResult& frame) {
  if (!frame.pair.frame) return "image";
  char buf[24];
  std::snprintf(buf, sizeof buf, "%04d", *frame.pair.frame);
  return buf;
}

CompareReport::CompareReport(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(fs::path(dir_) / "frames", ec);
  if (ec) throw WriteError("cannot write report " + dir_ + ": " + ec.message());
  for (const fs::directory_entry& e : fs::directory_iterator(fs::path(dir_) / "frames", ec)) {
    const std::string name = e.path().filename().string();
    for (const char* suffix : kPictureSuffixes)
      if (ends_with(name, suffix)) fs::remove(e.path(), ec);
  }
}

void CompareReport::add(const FrameResult& frame, const StoredImage* a, const StoredImage* b,
                        const Canvas* difference) {
  const std::string key = frame_key(frame);
  Pictures& p = pictures_[key];
  auto put = [&](const Canvas& canvas, const char* suffix) {
    const std::string rel = "frames/" + key + suffix;
    write_canvas((fs::path(dir_) / rel).string(), canvas);
    return Picture{rel, canvas.width(), canvas.height()};
  };
  if (a) p.reference = put(*display_canvas(*a), kPictureSuffixes[0]);
  if (b) p.result = put(*display_canvas(*b), kPictureSuffixes[1]);
  if (difference) p.difference = put(*difference, kPictureSuffixes[2]);
}

std::string CompareReport::finish(const CompareRun& run) {
  const CompareRequest& rq = run.request;
  const Verdict verdict = run.verdict();
  const CompareThresholds& t = rq.thresholds;
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += std::string("<title>wingbeat compare: ") + verdict_word(verdict) + "</title>\n";
  h += std::string("<style>") + kStyle + "</style>\n</head>\n<body>\n";
  h += std::string("<h1>wingbeat compare: <span class=\"") + css_class(verdict) + "\">" +
       verdict_word(verdict) + "</span></h1>\n";
  h += "<p>A (reference): <code>" + util::html_escape(rq.a) + "</code><br>B (result): <code>" +
       util::html_escape(rq.b) + "</code><br>" + util::html_escape(frame_counts(run)) + "</p>\n";
  h += "<p class=\"small\">--fail " + compare_number(t.fail) + " --failpercent " +
       compare_number(t.fail_percent) + " --hardfail " + compare_number(t.hard_fail) +
       " --allowfailures " + std::to_string(t.allow_failures) + " --warn " +
       compare_number(t.warn) + " --warnpercent " + compare_number(t.warn_percent) +
       " --hardwarn " + compare_number(t.hard_warn);
  if (t.fail_relative != 0 || t.warn_relative != 0)
    h += " --failrelative " + compare_number(t.fail_relative) + " --warnrelative " +
         compare_number(t.warn_relative);
  h += "</p>\n";

  h += "<table>\n<tr><th>frame</th><th>verdict</th><th>mean</th><th>RMS</th><th>PSNR</th>"
       "<th>max error @ (x, y, channel)</th><th>&gt;warn</th><th>&gt;fail</th>"
       "<th style=\"text-align:left\">why</th></tr>\n";
  for (const FrameResult& f : run.frames) {
    const std::string key = frame_key(f);
    const std::string name = f.pair.frame ? std::to_string(*f.pair.frame) : "image";
    const std::string label =
        pictures_.count(key) ? "<a href=\"#f" + key + "\">" + name + "</a>" : name;
    h += "<tr><td>" + label + "</td><td class=\"" + css_class(f.comparison.verdict) + "\">" +
         frame_word(f) + "</td>" + stats_cells(f) + "<td class=\"why\">" +
         util::html_escape(f.comparison.reason) + "</td></tr>\n";
  }
  h += "</table>\n";
  if (!pictures_.empty()) h += "<p class=\"small\">" + legend(rq.diff_options) + "</p>\n";

  for (const FrameResult& f : run.frames) {
    const auto it = pictures_.find(frame_key(f));
    if (it == pictures_.end()) continue;
    const Pictures& p = it->second;
    const std::string title = f.pair.frame ? "Frame " + std::to_string(*f.pair.frame) : "Image";
    h += "<section id=\"f" + it->first + "\">\n<h2>" + title + ": <span class=\"" +
         css_class(f.comparison.verdict) + "\">" + frame_word(f) + "</span></h2>\n";
    h += "<p>" + util::html_escape(f.comparison.reason) + "<br><span class=\"small\">A: " +
         util::html_escape(f.pair.a.empty() ? "(none)" : f.pair.a) +
         " &nbsp; B: " + util::html_escape(f.pair.b.empty() ? "(none)" : f.pair.b) +
         "</span></p>\n";
    h += "<div class=\"images\">\n";
    const double scale =
        display_scale(std::max({p.reference.width, p.result.width, p.difference.width}));
    h += figure(p.reference, scale, "A, reference");
    // The flip only where the two are the same size: a mismatch is shown
    // as it is.
    const Picture& a = p.reference;
    const Picture& b = p.result;
    if (!b.src.empty() && !a.src.empty() && a.width == b.width && a.height == b.height) {
      h += "<figure class=\"flip\"><a href=\"" + util::html_escape(b.src) + "\">" +
           img(b.src, b.width, b.height, scale, "main") +
           img(a.src, a.width, a.height, scale, "alt") +
           "</a><figcaption>B, result (hover: flips to A)</figcaption></figure>\n";
    } else {
      h += figure(b, scale, "B, result");
    }
    if (!p.difference.src.empty() || f.comparison.stats)
      h += figure(p.difference, scale, "difference");
    h += "</div>\n</section>\n";
  }
  h += "<p class=\"small\">Written by wingbeat compare.</p>\n</body>\n</html>\n";

  const std::string path = (fs::path(dir_) / "index.html").string();
  write_file_atomically(path,
                        std::span(reinterpret_cast<const unsigned char*>(h.data()), h.size()));
  return path;
}

}  // namespace wingbeat::image
