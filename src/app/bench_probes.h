// The measurements of `wingbeat bench` beside the frame itself: the machine,
// flock updates, motion alone and a child process's peak memory.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/bench_result.h"
#include "scene/scene_desc.h"

namespace wingbeat::app {

// "1,100,1000" as bird counts for a flock's --*-sizes flag; nullopt unless
// each is a whole number of at least 1 and they are separated by commas.
std::optional<std::vector<int>> parse_bird_counts(const std::string& text);

// CPU model and hardware threads, compiler; load average now.
BenchMachine describe_machine();
double load_average();

// Seconds per frame of Renderer::update (poses, instance transforms,
// top-level commit) for the first n birds of `flock`, for each n: the median
// over a few frames around the middle of its clip.
std::vector<std::pair<int, double>> flock_update_seconds(const scene::SceneDesc& flock,
                                                         const std::vector<int>& sizes);

// Poses per second on this thread for the first `birds` birds of `flock` at
// every frame of its clip: a motion::PoseBatch::pose_all of them per frame
// (`batched`), or motion::pose one at a time.
double motion_poses_per_second(const scene::SceneDesc& flock, int birds, double min_seconds,
                               bool batched);

// Runs this program with `args` in a child process and returns the child's
// peak resident memory in MB (from wait4's ru_maxrss), so that the bench's own
// memory is not counted. RunError if the child fails.
double child_peak_rss_mb(const std::vector<std::string>& args);

}  // namespace wingbeat::app
