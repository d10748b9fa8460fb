// [render] and [output]: how frames are made and where they go.
#include <algorithm>
#include <array>
#include <utility>

#include "scene/output_pattern.h"
#include "scene/parse_parts.h"
#include "util/limits.h"

namespace wingbeat::scene::detail {
namespace {

constexpr std::array<std::string_view, 17> kRenderKeys = {"resolution",
                                                          "spp",
                                                          "shutter",
                                                          "seed",
                                                          "time_steps",
                                                          "draw_route",
                                                          "draw_control_points",
                                                          "route_radius",
                                                          "isa",
                                                          "threads",
                                                          "route_color",
                                                          "passes",
                                                          "cryptomatte_levels",
                                                          "filter",
                                                          "noise_threshold",
                                                          "min_spp",
                                                          "view"};

constexpr std::array<std::string_view, 6> kPasses = {"beauty",      "depth",  "normal",
                                                     "cryptomatte", "vector", "id"};
// The views of the project's OCIO config (share/ocio/config.ocio, docs/colour.md).
constexpr std::array<std::string_view, 2> kViewNames = {"standard", "filmic"};
constexpr std::array<std::string_view, 2> kOutputKeys = {"pattern", "alpha"};

using Filter = RenderDesc::Filter;
constexpr std::array<std::pair<std::string_view, Filter>, 3> kFilters = {
    {{"box", Filter::Box},
     {"gaussian", Filter::Gaussian},
     {"blackman-harris", Filter::BlackmanHarris}}};
constexpr std::array<std::string_view, 3> kFilterNames = {"box", "gaussian", "blackman-harris"};

// Embree's `isa=` device option names (empty: let Embree choose).
constexpr std::array<std::string_view, 5> kIsas = {"sse2", "sse4.2", "avx", "avx2", "avx512"};

using Format = OutputDesc::Format;
constexpr std::array<std::pair<std::string_view, Format>, 6> kExtensions = {
    {{".exr", Format::Exr},
     {".png", Format::Png},
     {".tif", Format::Tiff},
     {".tiff", Format::Tiff},
     {".jpg", Format::Jpeg},
     {".jpeg", Format::Jpeg}}};

constexpr std::int64_t kMaxSide = util::kMaxImageSide;
constexpr std::int64_t kMaxCryptomatteLevels = 16;  // eight EXR layers per Cryptomatte

std::string lowercase(std::string s) {
  for (char& c : s) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return s;
}

// The extension of the pattern's last path component, or "".
std::string extension_of(const std::string& pattern) {
  const auto slash = pattern.find_last_of('/');
  const auto dot = pattern.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return pattern.substr(dot);
}

// `passes = ["beauty", "depth", ...]`: each name once, beauty among them
// (every format writes it; the EXR's other layers are added to it).
PassSet parse_passes(const std::string& file, const TableReader& t, const toml::node& node) {
  const std::string path = t.key_path("passes");
  const auto* a = node.as_array();
  if (!a) t.fail("passes", "expected an array of pass names, found " + describe(node));
  PassSet set{false, false, false, false, false, false};
  bool* flags[] = {&set.beauty, &set.depth, &set.normal, &set.cryptomatte, &set.vector, &set.id};
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& item = *a->get(i);
    const auto* name = item.as_string();
    if (!name)
      throw scene_error(file, pos_of(item), index_path(path, i),
                        "expected a pass name, found " + describe(item));
    std::size_t k = 0;
    while (k < kPasses.size() && kPasses[k] != name->get()) ++k;
    if (k == kPasses.size())
      throw scene_error(file, pos_of(item), index_path(path, i),
                        unknown_name_message("pass", name->get(), kPasses));
    if (*flags[k])
      throw scene_error(file, pos_of(item), index_path(path, i),
                        "pass \"" + name->get() + "\" is listed twice");
    *flags[k] = true;
  }
  if (!set.beauty) t.fail("passes", "the passes must include \"beauty\" (R G B A)");
  return set;
}

}  // namespace

void parse_render(const std::string& file, const toml::node* node, RenderDesc& render) {
  if (!node) return;
  const TableReader t(file, expect_table(file, *node, "render"), "render", kRenderKeys);
  if (const auto* res = t.find("resolution")) {
    const std::string path = t.key_path("resolution");
    render.resolution_pos = pos_of(*res);
    const auto* a = res->as_array();
    if (!a || a->size() != 2) {
      t.fail("resolution", "expected 2 integers [width, height], found " + describe(*res));
    }
    int* sides[2] = {&render.width, &render.height};
    for (std::size_t i = 0; i < 2; ++i) {
      const toml::node& side = *a->get(i);
      const auto* v = side.as_integer();
      if (!v) {
        throw scene_error(file, pos_of(side), index_path(path, i),
                          "expected an integer, found " + describe(side));
      }
      if (v->get() < 1 || v->get() > kMaxSide) {
        throw scene_error(file, pos_of(side), index_path(path, i),
                          "expected an integer from 1 to " + std::to_string(kMaxSide) + ", found " +
                              std::to_string(v->get()));
      }
      *sides[i] = static_cast<int>(v->get());
    }
  }
  render.spp = static_cast<int>(t.integer("spp", 1, 65536).value_or(render.spp));
  render.shutter = t.number("shutter", Range::closed(0, 1)).value_or(render.shutter);
  render.seed = static_cast<std::uint32_t>(t.integer("seed", 0, 0xffffffffLL).value_or(0));
  render.time_steps = static_cast<int>(t.integer("time_steps", 1, 129).value_or(render.time_steps));
  render.draw_route = t.boolean("draw_route").value_or(render.draw_route);
  render.draw_control_points =
      t.boolean("draw_control_points").value_or(render.draw_control_points);
  render.route_radius =
      t.number("route_radius", Range::above_to(0, 1000)).value_or(render.route_radius);
  render.route_color = t.color("route_color").value_or(render.route_color);
  if (const auto isa = t.string("isa")) {
    bool known = isa->empty();
    for (const auto k : kIsas) known = known || k == *isa;
    if (!known) {
      std::string message = unknown_name_message("Embree ISA", *isa, kIsas);
      message.insert(message.size() - 1, ", or \"\" for Embree's choice");
      t.fail("isa", message);
    }
    render.isa = *isa;
  }
  render.threads = static_cast<int>(t.integer("threads", 0, 1024).value_or(render.threads));
  if (const auto* passes = t.find("passes")) render.passes = parse_passes(file, t, *passes);
  render.cryptomatte_levels =
      static_cast<int>(t.integer("cryptomatte_levels", 1, kMaxCryptomatteLevels)
                           .value_or(render.cryptomatte_levels));
  render.noise_threshold =
      t.number("noise_threshold", Range::closed(0, 1)).value_or(render.noise_threshold);
  render.min_spp = static_cast<int>(t.integer("min_spp", 1, 65536).value_or(render.min_spp));
  if (const auto filter = t.string("filter")) {
    bool known = false;
    for (const auto& [name, kind] : kFilters) {
      if (name == *filter) render.filter = kind, known = true;
    }
    if (!known) t.fail("filter", unknown_name_message("pixel filter", *filter, kFilterNames));
  }
  if (const auto view = t.string("view")) {
    if (std::find(kViewNames.begin(), kViewNames.end(), *view) == kViewNames.end())
      t.fail("view", unknown_name_message("view", *view, kViewNames));
    render.view = *view;
  }
}

void parse_output(const std::string& file, const toml::node* node, const std::string& clip_name,
                  OutputDesc& output) {
  output.pattern = "out/" + clip_name + "/frame.####.png";
  output.pattern_pos = {};
  std::optional<bool> alpha;
  if (node) {
    const TableReader t(file, expect_table(file, *node, "output"), "output", kOutputKeys);
    if (const auto pattern = t.string("pattern")) {
      output.pattern = *pattern;
      output.pattern_pos = t.pos("pattern");
      if (const std::string why = pattern_problem(*pattern); !why.empty()) t.fail("pattern", why);
    }
    alpha = t.boolean("alpha");
    const std::string ext = lowercase(extension_of(output.pattern));
    bool known = false;
    for (const auto& [e, format] : kExtensions) {
      if (e == ext) {
        output.format = format;
        known = true;
      }
    }
    if (!known) {
      t.fail("pattern", "unknown image format \"" + printable(ext.empty() ? "(none)" : ext) +
                            "\" (known: .exr, .png, .tif, .tiff, .jpg, .jpeg)");
    }
    if (output.format == Format::Jpeg && alpha.value_or(false)) {
      t.fail("alpha", "JPEG has no alpha channel; use .png, .tif or .exr, or alpha = false");
    }
  }
  output.alpha = alpha.value_or(output.format != Format::Jpeg);
}

}  // namespace wingbeat::scene::detail
