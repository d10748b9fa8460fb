#include "regress/compare_sequence.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <set>

#include "frames/frame_pattern.h"
#include "frames/frame_reader.h"

namespace fs = std::filesystem;

namespace wingbeat::image {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// Still-image extensions OIIO can read ("openexr:exr,sxr;tiff:tif,…"),
// leaving out movie, null and terminal plugins that a frame folder never holds.
const std::set<std::string>& image_extensions() {
  static const std::set<std::string> extensions = [] {
    std::set<std::string> out;
    const std::string list = OIIO::get_string_attribute("extension_list");
    std::size_t start = 0;
    while (start < list.size()) {
      const std::size_t end = std::min(list.find(';', start), list.size());
      const std::string entry = list.substr(start, end - start);
      start = end + 1;
      const std::size_t colon = entry.find(':');
      if (colon == std::string::npos) continue;
      const std::string plugin = entry.substr(0, colon);
      if (plugin == "ffmpeg" || plugin == "null" || plugin == "term" || plugin == "openvdb")
        continue;
      std::size_t s = colon + 1;
      while (s <= entry.size()) {
        const std::size_t e = std::min(entry.find(',', s), entry.size());
        if (e > s) out.insert("." + lower(entry.substr(s, e - s)));
        s = e + 1;
      }
    }
    return out;
  }();
  return extensions;
}

bool is_image_name(const fs::path& name) {
  return image_extensions().count(lower(name.extension().string())) > 0;
}

bool is_digit(char c) {
  return std::isdigit(static_cast<unsigned char>(c)) != 0;
}

std::optional<int> parse_int(std::string_view text) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// Where the first frame placeholder of a file name starts: a '#' or a printf
// "%d" / "%0Nd".
std::size_t first_placeholder(const std::string& name) {
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (name[i] == '#') return i;
    if (name[i] == '%') {
      std::size_t j = i + 1;
      while (j < name.size() && is_digit(name[j])) ++j;
      if (j < name.size() && name[j] == 'd') return i;
    }
  }
  return std::string::npos;
}

void add_frame(std::map<int, std::string>& frames, int frame, const std::string& path,
               const std::string& arg) {
  const auto [it, fresh] = frames.emplace(frame, path);
  if (!fresh)
    throw CompareInputError("'" + arg + "': frame " + std::to_string(frame) + " is both " +
                            it->second + " and " + path +
                            "; give a frame pattern such as frame.####.png instead of a folder");
}

std::map<int, std::string> list_pattern(const std::string& pattern) {
  const fs::path p(pattern);
  const std::string name = p.filename().string();
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (first_placeholder(p.parent_path().string()) != std::string::npos)
    throw CompareInputError("'" + pattern + "': frame placeholders must be in the file name");
  const std::size_t at = first_placeholder(name);
  const std::string prefix = name.substr(0, at);
  std::map<int, std::string> frames;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return frames;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const std::string file = entry.path().filename().string();
    if (file.compare(0, prefix.size(), prefix) != 0) continue;
    std::size_t end = prefix.size();
    if (end < file.size() && file[end] == '-') ++end;
    while (end < file.size() && is_digit(file[end])) ++end;
    const auto frame = parse_int(std::string_view(file).substr(prefix.size(), end - prefix.size()));
    // The expansion must give back this very name: padding and the rest of
    // the pattern checked in one step.
    if (!frame || expand_pattern(name, *frame) != file || !entry.is_regular_file(ec)) continue;
    add_frame(frames, *frame, (p.has_parent_path() ? dir / file : fs::path(file)).string(),
              pattern);
  }
  return frames;
}

std::map<int, std::string> list_folder(const std::string& folder) {
  std::map<int, std::string> frames;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
    const fs::path& path = entry.path();
    const std::string stem = path.stem().string();
    if (stem.empty() || stem[0] == '.' || !is_image_name(path) || !entry.is_regular_file(ec))
      continue;
    std::size_t end = stem.size();
    while (end > 0 && !is_digit(stem[end - 1])) --end;
    std::size_t begin = end;
    while (begin > 0 && is_digit(stem[begin - 1])) --begin;
    if (begin == end) continue;
    if (const auto frame = parse_int(std::string_view(stem).substr(begin, end - begin)))
      add_frame(frames, *frame, path.string(), folder);
  }
  if (ec) throw ReadError("cannot read folder " + folder + ": " + ec.message());
  return frames;
}

std::map<int, std::string> frames_or_throw(const std::string& arg, const char* side) {
  std::map<int, std::string> frames = list_sequence(arg);
  if (frames.empty())
    throw ReadError(std::string("no frames found for ") + side + " '" + arg + "'");
  return frames;
}

}  // namespace

bool is_sequence(const std::string& arg) {
  std::error_code ec;
  if (fs::is_directory(arg, ec)) return true;
  if (fs::is_regular_file(arg, ec)) return false;  // even a file with '#' in its name
  return with_frame_placeholder(arg) == arg;
}

std::map<int, std::string> list_sequence(const std::string& arg) {
  std::error_code ec;
  if (fs::is_directory(arg, ec)) return list_folder(arg);
  return list_pattern(arg);
}

std::vector<ComparePair> match_inputs(const std::string& a, const std::string& b) {
  const bool seq_a = is_sequence(a), seq_b = is_sequence(b);
  std::error_code ec;
  if (!seq_a && !seq_b) return {{std::nullopt, a, b}};
  if (!seq_a && fs::is_directory(b, ec))
    return {{std::nullopt, a, (fs::path(b) / fs::path(a).filename()).string()}};
  if (!seq_b && fs::is_directory(a, ec))
    return {{std::nullopt, (fs::path(a) / fs::path(b).filename()).string(), b}};
  if (seq_a != seq_b)
    throw CompareInputError("'" + (seq_a ? a : b) + "' is a sequence but '" + (seq_a ? b : a) +
                            "' is one image; compare two images or two sequences");
  const auto fa = frames_or_throw(a, "A"), fb = frames_or_throw(b, "B");
  std::map<int, ComparePair> pairs;
  for (const auto& [frame, path] : fa) pairs[frame] = {frame, path, ""};
  for (const auto& [frame, path] : fb) {
    auto& pair = pairs[frame];
    pair.frame = frame;
    pair.b = path;
  }
  std::vector<ComparePair> out;
  for (auto& [frame, pair] : pairs) out.push_back(std::move(pair));
  return out;
}

}  // namespace wingbeat::image
