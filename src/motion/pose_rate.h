// How fast poses are made (issue 15's motion measure, shared by the bench's
// motion probe and tools/motion_probe): bird-frames per second of this
// thread's CPU time, not the wall clock, so one core's speed shows even when
// other processes share the cores.
#pragma once

#include <functional>
#include <span>

namespace wingbeat::motion {

// Calls pose_frame(time) for every time of `frame_times` in turn, again and
// again until at least `min_seconds` of this thread's CPU time have passed,
// and returns birds · frames posed per CPU second. pose_frame poses `birds`
// birds at that time and returns a sum of their poses (summed here so that
// the compiler cannot drop them).
double bird_frames_per_cpu_second(std::span<const double> frame_times, double birds,
                                  double min_seconds,
                                  const std::function<double(double)>& pose_frame);

}  // namespace wingbeat::motion
