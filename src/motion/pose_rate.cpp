#include "motion/pose_rate.h"

#include <time.h>

namespace wingbeat::motion {

namespace {

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace

double bird_frames_per_cpu_second(std::span<const double> frame_times, double birds,
                                  double min_seconds,
                                  const std::function<double(double)>& pose_frame) {
  if (frame_times.empty() || birds <= 0) return 0;
  volatile double sink = 0;
  double count = 0;
  const double start = thread_cpu_seconds();
  do {
    double sum = 0;
    for (const double time : frame_times) sum += pose_frame(time);
    sink = sink + sum;
    count += double(frame_times.size()) * birds;
  } while (thread_cpu_seconds() - start < min_seconds);
  return count / (thread_cpu_seconds() - start);
}

}  // namespace wingbeat::motion
