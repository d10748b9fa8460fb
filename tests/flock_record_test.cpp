// Flocks that fly as flocks, checked on the motion record the way a user
// would check it (docs/flocks.md): spacing, the turning wave, alignment,
// determinism over thread counts, and the natural model's rules along the
// simulated routes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "record_table.h"
#include "test_support.h"

using namespace wingbeat::testing;
namespace fs = std::filesystem;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

struct Row {
  int frame;
  double time, x, y, z, speed, heading, climb, bank, tip_l_y, tip_r_y, span, arm1_flap;
  std::string bird, mode;
  bool limited;  // the route asks for more bank or climb than the species has
};

struct Record {
  std::vector<Row> rows;
  std::map<int, std::vector<const Row*>> frames;         // frame → its rows, bird order
  std::map<std::string, std::vector<const Row*>> birds;  // bird → its rows, frame order
  std::string text;
};

// Runs `wingbeat motion` and reads the record by column name.
Record record_of(const std::string& scene, const std::string& extra = "") {
  const fs::path csv = test_case_dir("flock_record") /
                       (fs::path(scene).stem().string() + std::to_string(extra.size()) + ".csv");
  const CommandRun r =
      run_wingbeat("motion " + source_path(scene) + " --csv " + csv.string() + " " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  Record rec;
  rec.text = read_text(csv);
  std::stringstream in(rec.text);
  std::string line;
  std::getline(in, line);
  const auto header = split_csv_line(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* name : {"species", "span_m", "x", "heading_deg", "bank_deg", "limited"})
    EXPECT_TRUE(col.count(name)) << name;
  while (std::getline(in, line)) {
    const auto c = split_csv_line(line);
    const auto num = [&](const char* name) { return std::stod(c.at(col.at(name))); };
    rec.rows.push_back({std::stoi(c[col["frame"]]), num("time_s"), num("x"), num("y"), num("z"),
                        num("speed"), num("heading_deg") * kDeg, num("climb_deg") * kDeg,
                        num("bank_deg") * kDeg, num("tip_l_y"), num("tip_r_y"), num("span_m"),
                        num("arm1_flap_deg") * kDeg, c[col["bird"]], c[col["mode"]],
                        c.at(col.at("limited")) == "1"});
  }
  for (const Row& row : rec.rows) {
    rec.frames[row.frame].push_back(&row);
    rec.birds[row.bird].push_back(&row);
  }
  return rec;
}

// The smallest distance between two birds' bodies over the whole clip, in
// mean spans of the pair.
double closest_pair(const Record& rec, int& frame) {
  double least = 1e300;
  for (const auto& [f, rows] : rec.frames) {
    for (std::size_t i = 0; i < rows.size(); ++i)
      for (std::size_t j = i + 1; j < rows.size(); ++j) {
        const Row &a = *rows[i], &b = *rows[j];
        const double d = std::hypot(a.x - b.x, a.y - b.y, a.z - b.z) / (0.5 * (a.span + b.span));
        if (d < least) least = d, frame = f;
      }
  }
  return least;
}

double angle_diff(double a, double b) {
  return std::remainder(a - b, 2 * std::numbers::pi);
}

TEST(FlockRecord, NoTwoBodiesCloserThanTheirMeanSpan) {
  for (const char* scene :
       {"scenes/flock.toml", "scenes/flock_1000.toml", "tests/flock_scenes/dense.toml"}) {
    const Record rec = record_of(scene);
    ASSERT_FALSE(rec.frames.empty()) << scene;
    int frame = 0;
    const double least = closest_pair(rec, frame);
    std::printf("%s: closest pair %.3f mean spans (frame %d)\n", scene, least, frame);
    EXPECT_GE(least, 1.0) << scene << " frame " << frame;
  }
}

TEST(FlockRecord, ATurnReachesTheBackOfTheFlockLaterThanTheFront) {
  const Record rec = record_of("tests/flock_scenes/turn200.toml");
  ASSERT_EQ(rec.birds.size(), 200u);
  // Each bird's turn time: when its heading has turned half of the route's
  // 90°. Front and back: the fifth of the birds farthest ahead and behind
  // at the start (the route starts along +X).
  struct Turn {
    double start_x, time;
  };
  std::vector<Turn> turns;
  for (const auto& [name, rows] : rec.birds) {
    const double h0 = rows.front()->heading;
    double when = -1;
    for (const Row* r : rows)
      if (std::abs(angle_diff(r->heading, h0)) > 45 * kDeg) {
        when = r->time;
        break;
      }
    ASSERT_GE(when, 0) << name << " never turned";
    turns.push_back({rows.front()->x, when});
  }
  std::sort(turns.begin(), turns.end(),
            [](const Turn& a, const Turn& b) { return a.start_x > b.start_x; });
  const std::size_t fifth = turns.size() / 5;
  double front = 0, back = 0;
  for (std::size_t i = 0; i < fifth; ++i) {
    front += turns[i].time / static_cast<double>(fifth);
    back += turns[turns.size() - 1 - i].time / static_cast<double>(fifth);
  }
  std::printf("turn at 45°: front fifth %.2f s, back fifth %.2f s, delay %.2f s\n", front, back,
              back - front);
  // The front and back fifths start about 20 m apart, 1.7 s at 12 m/s.
  EXPECT_GT(back - front, 1.0);
  EXPECT_LT(back - front, 3.0);
}

// Edge birds lag in a turn (Hemelrijk and Hildenbrandt 2011): all fly one
// speed, so those on the outside of the bend, with the longer way round,
// fall back against the flock and the inner ones move up.
TEST(FlockRecord, OuterBirdsFallBackInATurn) {
  const Record rec = record_of("tests/flock_scenes/turn200.toml");
  const auto& first = rec.frames.begin()->second;
  const auto& last = rec.frames.rbegin()->second;
  ASSERT_EQ(first.size(), last.size());
  // The route runs along +X, then turns towards +Z: +Z is the inside.
  double mean_x = 0, mean_z = 0;
  for (std::size_t i = 0; i < first.size(); ++i) mean_x += first[i]->x, mean_z += last[i]->z;
  mean_x /= static_cast<double>(first.size());
  mean_z /= static_cast<double>(first.size());
  struct Bird {
    double side, lag;  // side: where across the flock it starts; lag: metres lost
  };
  std::vector<Bird> birds;
  for (std::size_t i = 0; i < first.size(); ++i) {
    ASSERT_EQ(first[i]->bird, last[i]->bird);
    birds.push_back({first[i]->z, (first[i]->x - mean_x) - (last[i]->z - mean_z)});
  }
  std::sort(birds.begin(), birds.end(),
            [](const Bird& a, const Bird& b) { return a.side < b.side; });
  const std::size_t fifth = birds.size() / 5;
  double outer = 0, inner = 0;
  for (std::size_t i = 0; i < fifth; ++i) {
    outer += birds[i].lag / static_cast<double>(fifth);
    inner += birds[birds.size() - 1 - i].lag / static_cast<double>(fifth);
  }
  std::printf("through the turn: the outer fifth falls back %.2f m, the inner fifth %.2f m\n",
              outer, inner);
  EXPECT_GT(outer - inner, 3.0);
}

TEST(FlockRecord, HeadingsStayAlignedInStraightFlight) {
  const Record rec = record_of("tests/flock_scenes/straight200.toml");
  double worst = 0;
  int worst_frame = 0;
  for (const auto& [f, rows] : rec.frames) {
    // Root mean square of each bird's heading and climb off the flock's mean.
    double sx = 0, sz = 0;
    for (const Row* r : rows) sx += std::sin(r->heading), sz += std::cos(r->heading);
    const double mean = std::atan2(sx, sz);
    double sum = 0;
    for (const Row* r : rows) {
      const double dh = angle_diff(r->heading, mean);
      sum += dh * dh + r->climb * r->climb;
    }
    const double rms = std::sqrt(sum / static_cast<double>(rows.size()));
    if (rms > worst) worst = rms, worst_frame = f;
  }
  std::printf("straight flight: heading+climb spread at most %.2f° (frame %d)\n", worst / kDeg,
              worst_frame);
  EXPECT_LT(worst, 5 * kDeg);
}

// The simulation turns and climbs within each species' limits (with a
// margin for the route's cubic): no simulated route asks a bird for more
// bank or a steeper climb than it has, so a flock scene warns of neither.
TEST(FlockRecord, SimulatedRoutesStayWithinTheSpeciesLimits) {
  for (const char* scene : {"scenes/flock.toml", "scenes/flock_1000.toml", "scenes/flock_turn.toml",
                            "tests/flock_scenes/turn200.toml"}) {
    const Record rec = record_of(scene);
    ASSERT_FALSE(rec.rows.empty()) << scene;
    std::size_t limited = 0;
    std::string first;
    for (const Row& row : rec.rows)
      if (row.limited && limited++ == 0) first = row.bird + " frame " + std::to_string(row.frame);
    std::printf("%s: %zu of %zu bird-frames beyond their species' limits\n", scene, limited,
                rec.rows.size());
    EXPECT_EQ(limited, 0u) << scene << ": the first is " << first;
  }
}

TEST(FlockRecord, SameRecordWithOneAndTwoThreads) {
  const Record one = record_of("tests/flock_scenes/dense.toml", "--threads 1");
  const Record two = record_of("tests/flock_scenes/dense.toml", "--threads 2");
  ASSERT_FALSE(one.text.empty());
  EXPECT_TRUE(one.text == two.text);
}

TEST(FlockRecord, TheNaturalModelsRulesHoldAlongSimulatedRoutes) {
  const Record rec = record_of("tests/flock_scenes/turn200.toml");
  int banked = 0, modes = 0;
  for (const auto& [name, rows] : rec.birds) {
    for (std::size_t k = 1; k < rows.size(); ++k) {
      const Row &a = *rows[k - 1], &b = *rows[k];
      const double dt = b.time - a.time;
      // Constant speed: the record's steps are the speed, within 1 %.
      const double step = std::hypot(b.x - a.x, b.y - a.y, b.z - a.z) / dt;
      EXPECT_NEAR(step, b.speed, 0.01 * b.speed) << name << " frame " << b.frame;
      EXPECT_NEAR(b.speed, rows.front()->speed, 1e-9) << name;
      // Modes follow the climb (spec §5: 0.05 of the direction's y, with the
      // 0.02 hysteresis band).
      if (b.mode == "ascent") {
        EXPECT_GT(std::sin(b.climb), 0.02) << name << " frame " << b.frame;
      } else if (b.mode == "descent") {
        EXPECT_LT(std::sin(b.climb), -0.02) << name << " frame " << b.frame;
      } else {
        EXPECT_LT(std::abs(std::sin(b.climb)), 0.08) << name << " frame " << b.frame;
      }
      ++modes;
      // Banks into the turn: heading towards +X is a left turn, the left
      // wingtip is then the lower one. The turn rate over ±0.25 s, the
      // natural model's bank smoothing. Only with the wings near level: at
      // the bottom of the stroke (flap -85°) both tips hang under the body
      // and their heights no longer show the roll.
      if (k < 6 || k + 6 >= rows.size() || std::abs(b.arm1_flap) > 45 * kDeg) continue;
      const double rate = angle_diff(rows[k + 6]->heading, rows[k - 6]->heading) /
                          (rows[k + 6]->time - rows[k - 6]->time);
      if (std::abs(rate) > 15 * kDeg && std::abs(b.bank) > 5 * kDeg) {
        EXPECT_EQ(rate > 0, b.tip_l_y < b.tip_r_y) << name << " frame " << b.frame;
        ++banked;
      }
    }
  }
  std::printf("banked samples checked: %d, mode samples: %d\n", banked, modes);
  EXPECT_GT(banked, 1000);
}

}  // namespace
