// A driver for profiling the batched poses (issue 15): plans a scene's birds,
// then poses every bird at every frame, frame after frame, as the bench's
// motion probe does, and prints bird-frames per second of this thread's CPU,
// how many lanes went to pose(), and what the tables hold. Not a test: it
// asserts nothing and its numbers are times.
//   pose_probe SCENE [batched|scalar|tables] [seconds] [birds]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "motion/mode_choice.h"
#include "motion/phase.h"
#include "motion/pose_batch.h"
#include "motion/pose_rate.h"
#include "scene/scene.h"

using namespace wingbeat;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: pose_probe SCENE [batched|scalar|tables] [seconds] [birds]\n");
    return 2;
  }
  const std::string mode = argc > 2 ? argv[2] : "batched";
  const double seconds = argc > 3 ? std::atof(argv[3]) : 2.0;
  const scene::SceneDesc sc = scene::load_scene(argv[1]);
  std::vector<motion::Flight> flights;
  const std::size_t birds = argc > 4 ? std::strtoul(argv[4], nullptr, 10) : sc.birds.size();
  for (std::size_t b = 0; b < std::min(birds, sc.birds.size()); ++b)
    flights.push_back(motion::plan(sc.birds[b], sc.clip));
  const motion::PoseBatch batch(flights);
  // Lanes that pose() takes: by the record (in_lanes false) and where the
  // SIMD lane itself hands over (the state's `limited` and climb spans).
  long deeper = 0, lanes = 0, scalar = 0, table_bytes = 0, nested = 0, steep = 0, blending = 0,
       holding = 0;
  for (int frame = 1; frame <= sc.clip.frame_count; ++frame)
    for (std::size_t b = 0; b < flights.size(); ++b) {
      const double t = sc.clip.time_of_frame(frame);
      const motion::Flight& f = flights[b];
      const motion::Pose p = motion::pose(f, t);
      ++lanes;
      blending += p.state.from_mode.has_value();
      holding += p.state.style != motion::Style::Flap;
      if (!batch.in_lanes(b, t)) {
        ++scalar;
        nested += p.state.from_mode.has_value();
        // How deep the blend from a blend goes (blended_joints' recursion).
        double alpha = 1;
        int e = motion::event_at(f, t, alpha), depth = 1;
        while (e > 1 && f.events[e].source_alpha < 1 && depth < 3) ++depth, --e;
        deeper += depth > 2;
      } else if (!f.climb_spans.empty() && p.state.climb >= f.desc.species.max_climb_rad) {
        ++steep;  // the SIMD lane hands a climb past the limit to pose()
      }
    }
  std::printf(
      "lanes %ld: to pose() %ld (%ld blends from blends, %ld of them deeper), steep %ld; "
      "blending %ld, holding %ld\n",
      lanes, scalar, nested, deeper, steep, blending, holding);
  long events = 0, glides = 0, arcs = 0;
  for (const motion::Flight& f : flights) {
    table_bytes += long(8 * (f.bank_table.size() + f.power_table.size() + f.phase_table.size()));
    events += long(f.events.size()), glides += long(f.glides.size()), arcs += long(f.arcs.size());
  }
  std::printf("a flight's mode events %.1f, glide events %.1f, arcs %.1f on average\n",
              double(events) / double(flights.size()), double(glides) / double(flights.size()),
              double(arcs) / double(flights.size()));
  std::printf("%zu birds, %d frames, target %s: %.2f %% of lanes to pose(), tables %.1f MB\n",
              flights.size(), sc.clip.frame_count, motion::pose_batch_target(),
              100.0 * double(scalar) / double(lanes), double(table_bytes) * 1e-6);
  std::vector<motion::Pose> poses(flights.size());
  std::vector<double> times;
  for (int frame = 1; frame <= sc.clip.frame_count; ++frame)
    times.push_back(sc.clip.time_of_frame(frame));
  const auto pose_frame = [&](double time) {
    double sum = 0;
    if (mode == "batched") {
      batch.pose_all(time, poses);
      for (const motion::Pose& p : poses) sum += p.tip_left.x;
    } else if (mode == "scalar") {
      for (const motion::Flight& f : flights) sum += motion::pose(f, time).tip_left.x;
    } else {  // the tables' reads alone: what memory costs a pose
      for (const motion::Flight& f : flights)
        sum += motion::sampled_at(f.bank_table, f.bank_t0, f.bank_step, time) +
               (f.power_table.empty()
                    ? 0
                    : motion::sampled_at(f.power_table, f.bank_t0, f.bank_step, time)) +
               motion::running_phase(f, time);
    }
    return sum;
  };
  const double rate =
      motion::bird_frames_per_cpu_second(times, double(flights.size()), seconds, pose_frame);
  std::printf("%s: %.3f M bird-frames/s (%.1f ns a pose)\n", mode.c_str(), rate * 1e-6, 1e9 / rate);
  return 0;
}
