// The motion record (spec §10 and the columns after it) read by column name,
// as a user's tool reads it: one map per row.
#pragma once

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace wingbeat::testing {

struct RecordTable {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;

  double num(std::size_t row, const std::string& column) const {
    return std::stod(rows.at(row).at(column));
  }
  const std::string& text(std::size_t row, const std::string& column) const {
    return rows.at(row).at(column);
  }
};

inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

inline RecordTable parse_record(const std::string& csv) {
  RecordTable t;
  std::stringstream in(csv);
  std::string line;
  if (!std::getline(in, line)) return t;
  t.header = split_csv_line(line);
  while (std::getline(in, line)) {
    const auto cells = split_csv_line(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < t.header.size() && i < cells.size(); ++i)
      row[t.header[i]] = cells[i];
    t.rows.push_back(std::move(row));
  }
  return t;
}

// `wingbeat motion SCENE --csv` into `dir`, read back; an empty table (and a
// test failure) when the command fails.
inline RecordTable motion_record(const std::filesystem::path& scene,
                                 const std::filesystem::path& dir) {
  const std::filesystem::path csv = dir / (scene.stem().string() + ".csv");
  const CommandRun r = run_wingbeat("motion " + scene.string() + " --csv " + csv.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return parse_record(read_text(csv));
}

}  // namespace wingbeat::testing
