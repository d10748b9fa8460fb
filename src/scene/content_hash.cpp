#include "scene/content_hash.h"

#include <initializer_list>
#include <sstream>
#include <string>

namespace wingbeat::scene {
namespace {

void erase_keys(toml::table& root, const char* table, std::initializer_list<const char*> keys) {
  if (toml::table* t = root[table].as_table())
    for (const char* key : keys) t->erase(key);
}

}  // namespace

std::uint64_t content_hash(const toml::table& root) {
  toml::table copy = root;
  erase_keys(copy, "clip", {"name"});
  erase_keys(copy, "output", {"pattern"});
  // render.view: the frame's hash takes the resolved display transform instead
  // (app/frame_check.h), which --view, --look, --ocio-config and $OCIO also
  // change, and which an EXR never goes through.
  erase_keys(copy, "render", {"threads", "resolution", "spp", "seed", "isa", "view"});
  std::ostringstream text;
  text << toml::toml_formatter(copy);
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a offset basis
  for (const char c : text.str()) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;  // FNV prime
  }
  return h;
}

}  // namespace wingbeat::scene
