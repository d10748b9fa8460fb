// What the motion tests measure on a record besides its columns: one bird's
// rows, and how far a joint turns from one row to the next.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "record_table.h"

namespace wingbeat::testing {

inline constexpr double kRadPerDegree = 3.14159265358979323846 / 180.0;

// The rows of one bird.
inline std::vector<std::size_t> rows_of(const RecordTable& rec, const std::string& bird) {
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < rec.rows.size(); ++i)
    if (rec.text(i, "bird") == bird) rows.push_back(i);
  return rows;
}

// A joint's span direction from its flap and sweep (spec §3: q_sweep·q_flap
// turns +X to (cos f cos s, sin f, cos f sin s)); the angle between two.
inline double joint_change_deg(double f0, double s0, double f1, double s1) {
  const double k = kRadPerDegree;
  f0 *= k, s0 *= k, f1 *= k, s1 *= k;
  const double dot = std::cos(f0) * std::cos(s0) * std::cos(f1) * std::cos(s1) +
                     std::sin(f0) * std::sin(f1) +
                     std::cos(f0) * std::sin(s0) * std::cos(f1) * std::sin(s1);
  return std::acos(std::clamp(dot, -1.0, 1.0)) / k;
}

// The largest frame-to-frame turn of joint 1 (arm1) or 2 (arm2) in a record.
inline double largest_joint_step(const RecordTable& rec, int joint) {
  const std::string f = joint == 1 ? "arm1_flap_deg" : "arm2_flap_deg";
  const std::string s = joint == 1 ? "arm1_sweep_deg" : "arm2_sweep_deg";
  double most = 0;
  for (std::size_t i = 1; i < rec.rows.size(); ++i)
    most = std::max(
        most, joint_change_deg(rec.num(i - 1, f), rec.num(i - 1, s), rec.num(i, f), rec.num(i, s)));
  return most;
}

// The one warning containing `needle` in a command's output, and the times
// " from A s to B s" it names after it; false (and a test failure) when it
// is missing, given twice or has no times.
inline bool warned_once(const std::string& output, const std::string& needle, double& from,
                        double& to) {
  const std::size_t at = output.find(needle);
  EXPECT_NE(at, std::string::npos) << output;
  if (at == std::string::npos) return false;
  EXPECT_EQ(output.find(needle, at + 1), std::string::npos) << "warned twice: " << output;
  const std::size_t times = output.find(" from ", at);
  const bool read = times != std::string::npos &&
                    std::sscanf(output.c_str() + times, " from %lf s to %lf s", &from, &to) == 2;
  EXPECT_TRUE(read) << output;
  return read;
}

// Rows with `limited` = 1 are exactly those from `from` to `to` (the
// warning's two decimals); how many.
inline int expect_limited_exactly(const RecordTable& rec, double from, double to) {
  int marked = 0;
  for (std::size_t i = 0; i < rec.rows.size(); ++i) {
    const double t = rec.num(i, "time_s");
    const bool inside = t >= from - 0.005 && t <= to + 0.005;
    EXPECT_EQ(rec.num(i, "limited") == 1, inside) << "t = " << t;
    marked += rec.num(i, "limited") == 1;
  }
  return marked;
}

}  // namespace wingbeat::testing
