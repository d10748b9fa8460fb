#include "frames/frame_metadata.h"

#include <charconv>

namespace wingbeat::image {
namespace {

template <typename T>
std::optional<T> parse_number(std::string_view text) {
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> metadata_fields(const FrameMetadata& m) {
  std::vector<std::pair<std::string, std::string>> fields;
  if (!m.scene.empty()) fields.emplace_back("wingbeat:scene", m.scene);
  if (m.frame) fields.emplace_back("wingbeat:frame", std::to_string(*m.frame));
  if (m.spp) fields.emplace_back("wingbeat:spp", std::to_string(*m.spp));
  if (m.seed) fields.emplace_back("wingbeat:seed", std::to_string(*m.seed));
  if (!m.embree_version.empty()) fields.emplace_back("wingbeat:embree_version", m.embree_version);
  if (!m.embree_isa.empty()) fields.emplace_back("wingbeat:embree_isa", m.embree_isa);
  if (!m.scene_hash.empty()) fields.emplace_back("wingbeat:scene_hash", m.scene_hash);
  if (!m.view.empty()) fields.emplace_back("wingbeat:view", m.view);
  return fields;
}

void set_metadata_field(FrameMetadata& m, std::string_view name, std::string_view text) {
  if (name == "wingbeat:scene") m.scene = text;
  if (name == "wingbeat:frame") m.frame = parse_number<int>(text);
  if (name == "wingbeat:spp") m.spp = parse_number<int>(text);
  if (name == "wingbeat:seed") m.seed = parse_number<std::uint64_t>(text);
  if (name == "wingbeat:embree_version") m.embree_version = text;
  if (name == "wingbeat:embree_isa") m.embree_isa = text;
  if (name == "wingbeat:scene_hash") m.scene_hash = text;
  if (name == "wingbeat:view") m.view = text;
}

}  // namespace wingbeat::image
