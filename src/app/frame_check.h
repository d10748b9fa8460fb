// Whether a frame on disk is the frame this scene, with these flags, would
// render: shared by `render --resume` (keep it or render it again) and
// `wingbeat check` (report it), so both judge a frame by the same rules.
#pragma once

#include <optional>
#include <string>

#include "frames/frame_image.h"
#include "frames/frame_metadata.h"
#include "scene/scene_desc.h"

namespace wingbeat::app {

// 16 hex digits: scene::content_hash of the scene file together with the
// resolved resolution, spp, seed and alpha (the flags that change pixels and
// override the file). Threads and output paths never change a pixel and are
// left out; the ISA is recorded and checked on its own.
std::string pixel_hash(const scene::SceneDesc& scene);

// The metadata a frame of `scene` gets when it is written.
image::FrameMetadata frame_metadata(const scene::SceneDesc& scene, int frame,
                                    const std::string& embree_version, const std::string& isa);

struct FrameState {
  enum class Kind { Whole, Missing, Truncated, Unreadable, OtherSettings };
  Kind kind = Kind::Missing;
  std::string reason;  // empty for Whole and Missing
};

// "whole", "missing", "truncated", "unreadable", "other-settings".
const char* kind_name(FrameState::Kind kind);

// Reads the frame at `path` and judges it: it must decode whole at the
// scene's size, hold frame `frame`, and carry this scene's spp, seed and
// pixel_hash (frames written before the hash was recorded are judged by what
// they do carry), have been written by this wingbeat version, and, when
// `isa` is given, have been made with that ISA.
// libpng's own lines about a damaged file are captured, not printed: they
// become the reason. `image`, when given, receives the decoded pixels.
FrameState inspect_frame(const std::string& path, const scene::SceneDesc& scene, int frame,
                         const std::string& hash, const std::optional<std::string>& isa = {},
                         image::FrameImage* image = nullptr);

}  // namespace wingbeat::app
