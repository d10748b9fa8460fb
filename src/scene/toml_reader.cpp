#include "scene/toml_reader.h"

#include <charconv>
#include <cmath>

#include "scene/suggest.h"

namespace wingbeat::scene {
namespace {

bool is_bare_key(std::string_view key) {
  if (key.empty()) return false;
  for (const char c : key) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string count_of(std::size_t n, std::string_view what) {
  return std::to_string(n) + " " + std::string(what) + (n == 1 ? "" : "s");
}

}  // namespace

SourcePos pos_of(const toml::node& node) {
  return {node.source().begin.line, node.source().begin.column};
}

SourcePos pos_of(const toml::key& key) {
  return {key.source().begin.line, key.source().begin.column};
}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // Plain digits for the magnitudes people write ("100000", not "1e+05"),
  // each the shortest text that reads back as the same double.
  const double magnitude = std::abs(value);
  const bool plain = magnitude == 0 || (magnitude >= 1e-4 && magnitude < 1e15);
  char buf[400];
  const auto result =
      std::to_chars(buf, buf + sizeof buf, value,
                    plain ? std::chars_format::fixed : std::chars_format::scientific);
  return std::string(buf, result.ptr);
}

std::string describe(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "string \"" + printable(node.as_string()->get(), 40) + "\"";
    case toml::node_type::integer:
      return "integer " + std::to_string(node.as_integer()->get());
    case toml::node_type::floating_point: {
      // "float 16.0", so that it reads as the float it is next to "expected an integer".
      std::string text = format_number(node.as_floating_point()->get());
      if (text.find_first_of(".eni") == std::string::npos) text += ".0";
      return "float " + text;
    }
    case toml::node_type::boolean:
      return node.as_boolean()->get() ? "boolean true" : "boolean false";
    case toml::node_type::array:
      return "array of " + count_of(node.as_array()->size(), "value");
    case toml::node_type::table:
      return "table";
    case toml::node_type::date:
      return "date";
    case toml::node_type::time:
      return "time";
    case toml::node_type::date_time:
      return "date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

std::string child_path(std::string_view parent, std::string_view key) {
  std::string k = is_bare_key(key) ? std::string(key) : "\"" + printable(key, 64) + "\"";
  if (parent.empty()) return k;
  return std::string(parent) + "." + k;
}

std::string index_path(std::string_view parent, std::size_t index) {
  return std::string(parent) + "[" + std::to_string(index) + "]";
}

bool Range::contains(double v) const {
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    if (!lo_open && !hi_open) return "from " + format_number(lo) + " to " + format_number(hi);
    if (lo_open && hi_open) {
      return "between " + format_number(lo) + " and " + format_number(hi) + " (exclusive)";
    }
    return std::string(lo_open ? "> " : ">= ") + format_number(lo) + " and " +
           (hi_open ? "< " : "<= ") + format_number(hi);
  }
  if (has_lo) return std::string(lo_open ? "> " : ">= ") + format_number(lo);
  if (has_hi) return std::string(hi_open ? "< " : "<= ") + format_number(hi);
  return "";
}

double read_number(const std::string& file, const toml::node& node, const std::string& path,
                   Range range) {
  double value = 0;
  if (const auto* i = node.as_integer()) {
    value = static_cast<double>(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    value = f->get();
    if (!std::isfinite(value)) {
      throw scene_error(file, pos_of(node), path,
                        "expected a finite number, found " + describe(node));
    }
  } else {
    throw scene_error(file, pos_of(node), path, "expected a number, found " + describe(node));
  }
  if (!range.contains(value)) {
    throw scene_error(file, pos_of(node), path,
                      "expected a number " + range.describe() + ", found " + format_number(value));
  }
  return value;
}

glm::dvec3 read_vec3(const std::string& file, const toml::node& node, const std::string& path,
                     Range each, std::string_view shape) {
  const auto* array = node.as_array();
  if (!array || array->size() != 3) {
    throw scene_error(file, pos_of(node), path,
                      "expected 3 numbers " + std::string(shape) + ", found " + describe(node));
  }
  glm::dvec3 v;
  for (int i = 0; i < 3; ++i) {
    v[i] = read_number(file, *array->get(static_cast<std::size_t>(i)),
                       index_path(path, static_cast<std::size_t>(i)), each);
  }
  return v;
}

std::string unknown_name_message(std::string_view what, std::string_view found,
                                 std::span<const std::string_view> names) {
  return "unknown " + std::string(what) + " \"" + printable(found, 40) + "\"" +
         did_you_mean(found, names) + " (known: " + join(names) + ")";
}

TableReader::TableReader(const std::string& file, const toml::table& table, std::string path,
                         std::span<const std::string_view> known)
    : file_(file), table_(table), path_(std::move(path)) {
  for (const auto& [key, value] : table_) {
    bool found = false;
    for (const auto k : known) found = found || k == key.str();
    if (!found) {
      const std::string kind = value.is_table() ? "table" : "key";
      throw scene_error(
          file_, pos_of(key), child_path(path_, key.str()),
          "unknown " + kind + did_you_mean(key.str(), known) + " (known: " + join(known) + ")");
    }
  }
}

SourcePos TableReader::pos(std::string_view key) const {
  const auto* node = find(key);
  return node ? pos_of(*node) : pos();
}

void TableReader::fail(std::string_view key, std::string_view message) const {
  throw scene_error(file_, pos(key), key_path(key), message);
}

void TableReader::fail_table(std::string_view message) const {
  throw scene_error(file_, pos(), path_, message);
}

void TableReader::reject(std::string_view key, std::string_view why) const {
  if (has(key)) fail(key, why);
}

void TableReader::fail_choice(std::string_view key, const std::string& found,
                              const std::vector<std::string_view>& names) const {
  fail(key, unknown_name_message(key, found, names));
}

std::optional<double> TableReader::number(std::string_view key, Range range) const {
  const auto* node = find(key);
  if (!node) return std::nullopt;
  return read_number(file_, *node, key_path(key), range);
}

std::optional<double> TableReader::angle_deg(std::string_view key, Range degrees) const {
  const auto deg = number(key, degrees);
  if (!deg) return std::nullopt;
  return *deg * kRadiansPerDegree;
}

std::optional<std::int64_t> TableReader::integer(std::string_view key, std::int64_t lo,
                                                 std::int64_t hi) const {
  const auto* node = find(key);
  if (!node) return std::nullopt;
  const auto* i = node->as_integer();
  if (!i) fail(key, "expected an integer, found " + describe(*node));
  const std::int64_t v = i->get();
  if (v < lo || v > hi) {
    fail(key, "expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi) +
                  ", found " + std::to_string(v));
  }
  return v;
}

std::optional<bool> TableReader::boolean(std::string_view key) const {
  const auto* node = find(key);
  if (!node) return std::nullopt;
  const auto* b = node->as_boolean();
  if (!b) fail(key, "expected true or false, found " + describe(*node));
  return b->get();
}

std::optional<std::string> TableReader::string(std::string_view key) const {
  const auto* node = find(key);
  if (!node) return std::nullopt;
  const auto* s = node->as_string();
  if (!s) fail(key, "expected a string, found " + describe(*node));
  return s->get();
}

std::optional<glm::dvec3> TableReader::vec3(std::string_view key, Range each) const {
  const auto* node = find(key);
  if (!node) return std::nullopt;
  return read_vec3(file_, *node, key_path(key), each);
}

std::optional<glm::dvec3> TableReader::color(std::string_view key) const {
  const auto* node = find(key);
  if (!node) return std::nullopt;
  return read_vec3(file_, *node, key_path(key), Range::at_least(0), "[r, g, b]");
}

namespace {

// The value at `key` as a T (a table, an array), nullptr without one; a scene
// error "expected WHAT, found ..." when it is something else.
template <class T>
const T* value_as(const TableReader& r, std::string_view key, const std::string& what) {
  const toml::node* node = r.find(key);
  if (!node) return nullptr;
  const T* value = node->as<T>();
  if (!value) r.fail(key, "expected " + what + ", found " + describe(*node));
  return value;
}

}  // namespace

const toml::table* TableReader::subtable(std::string_view key) const {
  return value_as<toml::table>(*this, key, "a table");
}

const toml::array* TableReader::array(std::string_view key) const {
  return value_as<toml::array>(*this, key, "an array");
}

}  // namespace wingbeat::scene
