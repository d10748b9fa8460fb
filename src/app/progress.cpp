#include "app/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "util/format.h"

namespace wingbeat::image {
namespace {

constexpr int kBarWidth = 30;

using util::format;

// Rays per second in millions, with one decimal.
std::string ray_rate(double rays, double seconds) {
  if (!(seconds > 0) || !(rays > 0)) return "";
  return format("%.1f Mrays/s", rays / seconds / 1e6);
}

}  // namespace

Progress::Progress(int total, bool quiet)
    : Progress(total, quiet, stderr, ::isatty(::fileno(stderr)) == 1) {}

Progress::Progress(int total, bool quiet, std::FILE* out, bool terminal)
    : total_(std::max(total, 0)),
      quiet_(quiet),
      terminal_(terminal),
      out_(out),
      start_(std::chrono::steady_clock::now()),
      last_(start_),
      last_tile_line_(start_) {}

Progress::~Progress() {
  finish();
}

std::string Progress::format_duration(double seconds) {
  const long long s = std::llround(std::max(seconds, 0.0));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%lld:%02lld", s / 60, s % 60);
  return buf;
}

std::string Progress::counter(int frame, int done) const {
  return "frame " + std::to_string(frame) + " (" + std::to_string(done) + "/" +
         std::to_string(total_) + ")";
}

void Progress::print(const std::string& line) {
  std::fputs(line.c_str(), out_);
  std::fflush(out_);
}

void Progress::advance(bool rendered) {
  const auto now = std::chrono::steady_clock::now();
  if (rendered) {
    ++rendered_;
    rendered_wall_ += std::chrono::duration<double>(now - last_).count();
  }
  last_ = now;
  ++done_;
}

void Progress::draw_bar(int frame) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fraction = total_ > 0 ? std::min(1.0, double(done_) / total_) : 1.0;
  const int filled = int(std::lround(fraction * kBarWidth));
  std::string line = "\r[" + std::string(std::size_t(filled), '#') +
                     std::string(std::size_t(kBarWidth - filled), '.') + "] " +
                     counter(frame, done_);
  line += "  elapsed " + format_duration(elapsed);
  if (done_ < total_ && rendered_ > 0)
    line += "  ETA " + format_duration(rendered_wall_ / rendered_ * (total_ - done_));
  // The average over the run: one frame's rate jumps with what is in view.
  if (const std::string rate = ray_rate(rays_, render_seconds_); !rate.empty()) line += "  " + rate;
  print(line + "\x1b[K");  // clear what a longer previous line left behind
  bar_open_ = true;
}

void Progress::frame_done(int frame, double seconds, double rays, std::string_view file) {
  advance(seconds > 0);
  rays_ += rays;
  render_seconds_ += seconds;
  if (quiet_) return;
  if (terminal_) return draw_bar(frame);
  std::string line = counter(frame, done_);
  if (!file.empty()) line += " " + std::string(file);
  line += format(" %.2f s", seconds);
  if (const std::string rate = ray_rate(rays, seconds); !rate.empty()) line += " " + rate;
  print(line + "\n");
}

void Progress::frame_skipped(int frame, std::string_view file) {
  advance(false);
  if (quiet_) return;
  if (terminal_) return draw_bar(frame);
  std::string line = counter(frame, done_);
  if (!file.empty()) line += " " + std::string(file);
  print(line + " complete on disk, skipped\n");
}

double Progress::eta_inside_frame(int done, int total) const {
  // This frame's rest at its own pace, then the frames after it at the
  // pace of those already rendered (or of this one, before any is).
  const double in_frame =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count();
  const double frame_total = in_frame * double(total) / double(done);
  const double per_frame = rendered_ > 0 ? rendered_wall_ / rendered_ : frame_total;
  return frame_total - in_frame + per_frame * std::max(0, total_ - done_ - 1);
}

void Progress::tiles_done(int frame, int done, int total) {
  if (quiet_ || done <= 0 || total <= 0) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_tile_line_).count();
  // A terminal redraws a few times a second, a log once a minute.
  if (since < (terminal_ ? 0.25 : log_interval_)) return;
  last_tile_line_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string line = counter(frame, done_ + 1) + " tiles " + std::to_string(done) + "/" +
                     std::to_string(total) + (terminal_ ? "  elapsed " : " elapsed ") +
                     format_duration(elapsed) + (terminal_ ? "  ETA " : " ETA ") +
                     format_duration(eta_inside_frame(done, total));
  if (terminal_) {
    print("\r" + line + "\x1b[K");
    bar_open_ = true;
  } else {
    print(line + "\n");
  }
}

void Progress::finish() {
  if (bar_open_) print("\n");
  bar_open_ = false;
}

}  // namespace wingbeat::image
