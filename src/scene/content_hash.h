// What a scene file says about its pixels, as one number: frames record it so
// that --resume and `wingbeat check` can tell a frame of this scene from one
// of an edited scene (issue 19: a changed fov kept six old frames).
#pragma once

#include <toml++/toml.h>

#include <cstdint>

namespace wingbeat::scene {

// FNV-1a (64 bit) of the parsed document printed by toml++ (keys sorted,
// comments, spacing and key order gone), without the keys that never change
// a pixel (clip.name, output.pattern, render.threads) and without those a
// command-line flag can override (render.resolution, spp, seed, isa, view):
// the frame's own metadata carries their resolved values.
std::uint64_t content_hash(const toml::table& root);

}  // namespace wingbeat::scene
