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
  //   terminal: [#####.....] frame 37 (12/120)  elapsed 0:42  ETA 6:18  3.2 Mrays/s
  //   log:      frame 37 (12/120) out/gull.0037.exr 3.51 s 3.2 Mrays/s
  // always the frame's own number, then how many of the run's frames are
  // done, whether the frames run 1, 2, 3... or are a selection.
  // A frame reported with 0 seconds counts as done but not towards the ETA.
  void frame_done(int frame, double seconds, double rays, std::string_view file = {});

  // Inside a long frame: `done` of its `total` tiles are finished (the
  // integrator's TileDone). The bar then shows the tiles and an ETA from the
  // frame's own pace; a log gets one line per `log_interval` at most:
  //   frame 37 (11/120) tiles 2040/8160 elapsed 2:00 ETA 6:01:10
  // so a slow task can be told from a stuck one.
  void tiles_done(int frame, int done, int total);
  void set_log_interval(double seconds) { log_interval_ = seconds; }

  // A frame not rendered because it is already complete on disk (--resume):
  // counted as done, left out of the ETA and the ray rate.
  void frame_skipped(int frame, std::string_view file = {});

  // Ends the bar's line so that later output starts on a fresh one.
  void finish();

  // m:ss, or h:mm:ss from an hour on.
  static std::string format_duration(double seconds);

 private:
  std::string counter(int frame, int done) const;
  double eta_inside_frame(int done, int total) const;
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
  double log_interval_ = 60;  // seconds between tile lines in a log
  std::chrono::steady_clock::time_point start_, last_, last_tile_line_;
};

}  // namespace wingbeat::image
