// Writing one frame to disk, atomically, in the format its extension names.
#pragma once

#include <string>

#include "frames/display_transform.h"
#include "frames/frame_image.h"
#include "frames/frame_metadata.h"
#include "frames/write_error.h"

namespace wingbeat::image {

struct WriteOptions {
  // false: PNG and TIFF get RGB only (the premultiplied colour is the frame
  // over black). JPEG never has alpha.
  bool alpha = true;
  // The view of PNG, TIFF and JPEG (null: the exact sRGB curve). EXR ignores it.
  const DisplayTransform* display = nullptr;
};

// By extension (case-insensitive):
//   .exr         half R G B A, float Z, half Normal.X Normal.Y Normal.Z, float id, half
//                forward.u/v backward.u/v, float Cryptomatte layers (the AOVs that are
//                present), ZIP compression, linear premultiplied (docs/compositing.md),
//                Rec.709 primaries and D65 white in `chromaticities`;
//   .png         8-bit display-encoded (options.display; sRGB without one), alpha un-premultiplied;
//   .tif .tiff   16-bit sRGB, alpha un-premultiplied, deflate compression;
//   .jpg .jpeg   8-bit sRGB, quality 95, no alpha.
// Only EXR holds the AOVs. Quantisation rounds to nearest without dither.
// Missing folders are created. The file appears complete under `path` or not
// at all; any failure throws WriteError naming `path`.
void write_frame(const std::string& path, const FrameImage& image, const FrameMetadata& metadata,
                 const WriteOptions& options = {});

}  // namespace wingbeat::image
