// What a long render tells the person waiting for it: one updating bar on a
// terminal, one line per frame in a log (a farm's, or a redirect).
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>

namespace wingbeat::image {

class Progress {
 public:
  // `total`: frames this run will render. Writes to stderr, as a bar when it is
  // a terminal; nothing at all when `quiet`.
  Progress(int total, bool quiet);
  // For tests and for callers with their own stream.
  Progress(int total, bool quiet, std::FILE* out, bool terminal);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();

  // Frame `frame` took `seconds` and traced `rays` rays; `file` is what was
  // written (may be empty).
  //   terminal: [#####.....] frame 12/120  elapsed 0:42  ETA 6:18  3.2 Mrays/s
  //   log:      frame 12/120 (out/gull.0012.exr) 3.51 s 3.2 Mrays/s
  // where 12/120 counts the frames done, and "frame 37 (12/30)" replaces it
  // when the frame numbers do not run 1, 2, 3... (a frame selection).
  // A frame reported with 0 seconds counts as done but not towards the ETA.
  void frame_done(int frame, double seconds, double rays, std::string_view file = {});

  // A frame not rendered because it is already complete on disk (--resume):
  // counted as done, left out of the ETA and the ray rate.
  void frame_skipped(int frame, std::string_view file = {});

  // Ends the bar's line so that later output starts on a fresh one.
  void finish();

  // m:ss, or h:mm:ss from an hour on.
  static std::string format_duration(double seconds);

 private:
  std::string counter(int frame) const;
  void print(const std::string& line);
  void draw_bar(int frame);
  void advance(bool rendered);

  int total_;
  bool quiet_, terminal_;
  std::FILE* out_;
  int done_ = 0;
  double rays_ = 0, render_seconds_ = 0;
  // Wall time between calls, over the frames actually rendered: includes
  // writing, which the frames' own seconds do not, and leaves out frames
  // skipped in no time, which would make the ETA far too hopeful.
  int rendered_ = 0;
  double rendered_wall_ = 0;
  bool bar_open_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace wingbeat::image
