// Whether a frame on disk is the frame this scene, with these flags, would
// render: shared by `render --resume` (keep it or render it again) and
// `wingbeat check` (report it), so both judge a frame by the same rules.
#pragma once

#include <optional>
#include <string>

#include "frames/display_transform.h"
#include "frames/frame_image.h"
#include "frames/frame_metadata.h"
#include "scene/scene_desc.h"

namespace wingbeat::app {

// What a frame's pixels go through after the film: nothing for an EXR, which
// stays scene-linear whatever the view, else the display transform
// (--ocio-config or $OCIO, --view, --look, the config's and its LUTs' values).
struct DisplayKey {
  std::string view;      // DisplayTransform::view_name(), "" for an EXR
  std::string identity;  // DisplayTransform::identity(), "" for an EXR
};
DisplayKey display_key(const std::string& format, const image::DisplayTransform& display);

// 16 hex digits: scene::content_hash of the scene file together with the
// resolved resolution, spp, seed and alpha (the flags that change pixels and
// override the file) and the display transform. Threads and output paths
// never change a pixel and are left out; the ISA is recorded and checked on
// its own.
std::string pixel_hash(const scene::SceneDesc& scene, const DisplayKey& display = {});

// The passes a frame file of `format` ("exr", "png", ...) holds: an EXR every
// selected one, the others the beauty only. A render keeps to these, so it
// neither builds the Cryptomatte and vector films for a PNG nor holds its
// depth, normal and id while the frame waits to be written (issue 17); the
// preflight counts the same (MemoryRequest).
scene::PassSet passes_for_format(const scene::PassSet& selected, const std::string& format);

// What a frame of this scene, with these flags, must say it is.
struct FrameKey {
  std::string hash;  // pixel_hash
  std::string view;  // DisplayKey::view
};
FrameKey frame_key(const scene::SceneDesc& scene, const DisplayKey& display);

// The metadata a frame of `scene` gets when it is written.
image::FrameMetadata frame_metadata(const scene::SceneDesc& scene, int frame, const FrameKey& key,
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
// pixel_hash and view (frames written before these were recorded are judged
// by what they do carry), have been written by this wingbeat version, and,
// when `isa` is given, have been made with that ISA.
// libpng's own lines about a damaged file are captured, not printed: they
// become the reason. `image`, when given, receives the decoded pixels.
FrameState inspect_frame(const std::string& path, const scene::SceneDesc& scene, int frame,
                         const FrameKey& key, const std::optional<std::string>& isa = {},
                         image::FrameImage* image = nullptr);

}  // namespace wingbeat::app
