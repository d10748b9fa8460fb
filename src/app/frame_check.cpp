#include "app/frame_check.h"

#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <utility>

#include "frames/captured_stderr.h"
#include "frames/frame_probe.h"
#include "frames/frame_reader.h"

namespace wingbeat::app {
namespace {

std::string text(auto v) {
  return std::to_string(v);
}

// OIIO's reasons can span lines and repeat the path; the caller's line
// already names it.
std::string one_line_reason(std::string reason, const std::string& path) {
  if (const auto at = reason.find(path + ": "); at != std::string::npos)
    reason.erase(0, at + path.size() + 2);
  while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
  for (char& c : reason)
    if (c == '\n') c = ';';
  return reason;
}

// What libpng printed while the file was read goes into the reason (once);
// anything else a library printed is passed on unchanged.
std::string with_captured(std::string reason, const std::string& captured) {
  const std::string png = image::libpng_errors(captured);
  if (!png.empty() && reason.find(png) == std::string::npos)
    reason += (reason.empty() ? "" : " (libpng: ") + png + (reason.empty() ? "" : ")");
  std::size_t start = 0;
  while (start < captured.size()) {
    std::size_t end = captured.find('\n', start);
    if (end == std::string::npos) end = captured.size();
    const std::string line = captured.substr(start, end - start);
    if (!line.empty() && line.rfind("libpng error: ", 0) != 0)
      std::fprintf(stderr, "%s\n", line.c_str());
    start = end + 1;
  }
  return reason;
}

std::optional<std::string> settings_differ(const image::FrameMetadata& m,
                                           const scene::SceneDesc& sc, int frame,
                                           const FrameKey& key,
                                           const std::optional<std::string>& isa) {
  if (m.frame && *m.frame != frame) return "it holds frame " + text(*m.frame);
  if (m.spp && *m.spp != sc.render.spp)
    return "it was made with spp " + text(*m.spp) + ", not " + text(sc.render.spp);
  if (m.seed && *m.seed != sc.render.seed)
    return "it was made with seed " + text(*m.seed) + ", not " + text(sc.render.seed);
  // An unpinned render records "avx2 (auto)": the ISA is the first word.
  if (isa && !m.embree_isa.empty() && m.embree_isa.substr(0, m.embree_isa.find(' ')) != *isa)
    return "it was made with ISA " + m.embree_isa + ", not " + *isa;
  // Another version may render other pixels from the same scene.
  const std::string software = "wingbeat " WINGBEAT_VERSION;
  if (m.software.rfind("wingbeat ", 0) == 0 && m.software != software)
    return "it was made by " + m.software + ", this is " + software;
  // The view by name first, as a user set it; the hash then also sees another
  // config, or the same view's curve edited.
  if (!m.view.empty() && m.view != key.view)
    return "it was made with the view \"" + m.view + "\", not \"" + key.view + "\"";
  if (!m.scene_hash.empty() && m.scene_hash != key.hash)
    return "it was made from another scene or other settings (scene hash " + m.scene_hash +
           ", now " + key.hash + ")";
  return std::nullopt;
}

}  // namespace

DisplayKey display_key(const std::string& format, const image::DisplayTransform& display) {
  if (format == "exr") return {};
  return {display.view_name(), display.identity()};
}

std::string pixel_hash(const scene::SceneDesc& sc, const DisplayKey& display) {
  std::uint64_t h = sc.content_hash;
  // FNV-1a over the resolved values, continuing from the file's hash.
  const auto mix = [&h](std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      h ^= (v >> (8 * i)) & 0xff;
      h *= 0x100000001b3ULL;
    }
  };
  mix(static_cast<std::uint64_t>(sc.render.width));
  mix(static_cast<std::uint64_t>(sc.render.height));
  mix(static_cast<std::uint64_t>(sc.render.spp));
  mix(sc.render.seed);
  mix(sc.output.alpha ? 1 : 0);
  // --cryptomatte-levels (the passes themselves are in the file's hash).
  if (sc.render.passes.cryptomatte) mix(static_cast<std::uint64_t>(sc.render.cryptomatte_levels));
  // The display transform: empty for an EXR, so its hash is what it was.
  for (const char c : display.identity) mix(static_cast<unsigned char>(c));
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

scene::PassSet passes_for_format(const scene::PassSet& selected, const std::string& format) {
  if (format == "exr") return selected;
  scene::PassSet beauty;
  beauty.depth = beauty.normal = beauty.id = false;
  return beauty;
}

FrameKey frame_key(const scene::SceneDesc& sc, const DisplayKey& display) {
  return {pixel_hash(sc, display), display.view};
}

image::FrameMetadata frame_metadata(const scene::SceneDesc& sc, int frame, const FrameKey& key,
                                    const std::string& embree_version, const std::string& isa) {
  image::FrameMetadata meta;
  meta.scene = sc.path;
  meta.frame = frame;
  meta.spp = sc.render.spp;
  meta.seed = sc.render.seed;
  meta.embree_version = embree_version;
  meta.embree_isa = isa;
  meta.scene_hash = key.hash;
  meta.view = key.view;
  return meta;
}

const char* kind_name(FrameState::Kind kind) {
  switch (kind) {
    case FrameState::Kind::Whole:
      return "whole";
    case FrameState::Kind::Missing:
      return "missing";
    case FrameState::Kind::Truncated:
      return "truncated";
    case FrameState::Kind::Unreadable:
      return "unreadable";
    case FrameState::Kind::OtherSettings:
      return "other-settings";
  }
  return "?";
}

FrameState inspect_frame(const std::string& path, const scene::SceneDesc& sc, int frame,
                         const FrameKey& key, const std::optional<std::string>& isa,
                         image::FrameImage* keep) {
  using Kind = FrameState::Kind;
  struct ::stat st {};
  if (::stat(path.c_str(), &st) != 0) return {Kind::Missing, ""};
  if (!S_ISREG(st.st_mode)) return {Kind::Unreadable, "it is not a regular file"};
  if (st.st_size == 0) return {Kind::Truncated, "it is empty"};
  image::FrameMetadata m;
  image::FrameImage img;
  {
    image::CapturedStderr captured;
    try {
      m = image::read_frame_metadata(path);  // the header: opens at all?
    } catch (const image::ReadError& e) {
      const std::string reason = one_line_reason(e.what(), path);
      return {Kind::Unreadable,
              "it does not open as an image: " + with_captured(reason, captured.release())};
    }
    if (keep) {  // --resume: the pixels are wanted (the preview)
      try {
        img = image::read_frame(path);
      } catch (const image::ReadError& e) {
        const std::string reason = one_line_reason(e.what(), path);
        return {Kind::Truncated,
                "it does not read back whole: " + with_captured(reason, captured.release())};
      }
    } else {  // check: decoding to the end is enough, and much faster
      const image::FrameProbe probe = image::probe_frame(path);
      if (!probe.complete)
        return {Kind::Truncated,
                "it does not read back whole: " +
                    with_captured(one_line_reason(probe.error, path), captured.release())};
      img.width = probe.width;
      img.height = probe.height;
    }
    with_captured("", captured.release());
  }
  if (img.width != sc.render.width || img.height != sc.render.height)
    return {Kind::OtherSettings, "it is " + text(img.width) + "x" + text(img.height) + ", not " +
                                     text(sc.render.width) + "x" + text(sc.render.height)};
  if (const auto why = settings_differ(m, sc, frame, key, isa)) return {Kind::OtherSettings, *why};
  if (keep) *keep = std::move(img);
  return {Kind::Whole, ""};
}

}  // namespace wingbeat::app
