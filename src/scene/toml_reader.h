// Typed, validated reads from toml++ tables. Every failure throws a
// SceneError naming the value's line:column and key path and saying what was
// expected and what was found; parsing code states only what it wants.
#pragma once

#include <toml++/toml.h>

#include <cmath>
#include <cstdint>
#include <glm/vec3.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scene/scene_desc.h"
#include "scene/scene_error.h"

namespace wingbeat::scene {

SourcePos pos_of(const toml::node& node);
SourcePos pos_of(const toml::key& key);

// "string \"abc\"", "integer 5", "float nan", "array of 2 values", "table"...
std::string describe(const toml::node& node);
// Shortest text that reads back as the same double ("0.1", "1e+30", "nan").
std::string format_number(double value);

// The key path of a child: `bird[0]` + `speed` -> `bird[0].speed`. Keys that
// are not bare TOML keys are quoted.
std::string child_path(std::string_view parent, std::string_view key);
std::string index_path(std::string_view parent, std::size_t index);

// An allowed interval for a number, with open or closed ends.
struct Range {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  bool lo_open = false, hi_open = false;

  static Range any() { return {}; }
  static Range at_least(double lo) { return {lo, HUGE_VAL, false, false}; }
  static Range above(double lo) { return {lo, HUGE_VAL, true, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }
  static Range above_to(double lo, double hi) { return {lo, hi, true, false}; }

  bool contains(double v) const;
  std::string describe() const;  // "> 0", "from 1 to 1000", "between 0 and 180 (exclusive)"
};

// Reads from a node that is not a table entry (an array element).
double read_number(const std::string& file, const toml::node& node, const std::string& path,
                   Range range);
glm::dvec3 read_vec3(const std::string& file, const toml::node& node, const std::string& path,
                     Range each, std::string_view shape = "[x, y, z]");

class TableReader {
 public:
  // Throws at once on a key not in `known`, suggesting the nearest known one.
  TableReader(const std::string& file, const toml::table& table, std::string path,
              std::span<const std::string_view> known);

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const toml::table& table() const { return table_; }
  SourcePos pos() const { return pos_of(table_); }
  // The value's position, or the table's when the key is absent.
  SourcePos pos(std::string_view key) const;
  std::string key_path(std::string_view key) const { return child_path(path_, key); }

  const toml::node* find(std::string_view key) const { return table_.get(key); }
  bool has(std::string_view key) const { return find(key) != nullptr; }

  [[noreturn]] void fail(std::string_view key, std::string_view message) const;
  [[noreturn]] void fail_table(std::string_view message) const;
  // Errors when a key is present that the chosen mode/kind does not use.
  void reject(std::string_view key, std::string_view why) const;

  std::optional<double> number(std::string_view key, Range range = Range::any()) const;
  std::optional<double> angle_deg(std::string_view key, Range degrees = Range::any()) const;
  std::optional<std::int64_t> integer(std::string_view key, std::int64_t lo, std::int64_t hi) const;
  std::optional<bool> boolean(std::string_view key) const;
  std::optional<std::string> string(std::string_view key) const;
  std::optional<glm::dvec3> vec3(std::string_view key, Range each = Range::any()) const;
  std::optional<glm::dvec3> color(std::string_view key) const;
  const toml::table* subtable(std::string_view key) const;
  const toml::array* array(std::string_view key) const;

  // One of a fixed set of names, e.g. camera.mode; unknown names list the
  // choices and suggest the nearest.
  template <typename T>
  std::optional<T> choice(std::string_view key,
                          std::span<const std::pair<std::string_view, T>> options) const {
    const auto name = string(key);
    if (!name) return std::nullopt;
    for (const auto& [option, value] : options) {
      if (option == *name) return value;
    }
    fail_choice(key, *name, names_of(options));
  }

 private:
  template <typename T>
  static std::vector<std::string_view> names_of(
      std::span<const std::pair<std::string_view, T>> options) {
    std::vector<std::string_view> names;
    for (const auto& option : options) names.push_back(option.first);
    return names;
  }
  [[noreturn]] void fail_choice(std::string_view key, const std::string& found,
                                const std::vector<std::string_view>& names) const;

  const std::string& file_;
  const toml::table& table_;
  std::string path_;
};

// The message for a name that is not one of `names`:
// `unknown species "gul"; did you mean 'gull'? (known: sparrow, pigeon, ...)`.
std::string unknown_name_message(std::string_view what, std::string_view found,
                                 std::span<const std::string_view> names);

}  // namespace wingbeat::scene
