// Helpers shared by the tests: scratch folders, and running the real
// `wingbeat` command.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace wingbeat::testing {

struct CommandRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

inline CommandRun run_wingbeat(const std::string& args) {
  const std::string cmd = std::string(WINGBEAT_BINARY) + " " + args + " 2>&1";
  CommandRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

inline std::string source_path(const std::string& rel) {
  return std::string(WINGBEAT_SOURCE_DIR) + "/" + rel;
}

// A fresh, empty folder for one test, under $WINGBEAT_TEST_TMP (set by ctest).
inline std::filesystem::path temp_dir(const std::string& name) {
  const char* base = std::getenv("WINGBEAT_TEST_TMP");
  std::filesystem::path p =
      std::filesystem::path(base && *base ? base : "/tmp/wingbeat-test") / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

// temp_dir named after the running test: <group>/<Suite>.<Test>.
inline std::filesystem::path test_case_dir(const std::string& group) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return temp_dir(group + "/" + info->test_suite_name() + "." + info->name());
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// Regular files anywhere below `dir`: what a command wrote (or did not).
inline std::size_t count_files(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for (auto& e : std::filesystem::recursive_directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

}  // namespace wingbeat::testing
