// Frame file names and frame selections, written the way render farms and
// compositors write them.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace wingbeat::image {

// A pattern with a frame placeholder: returned unchanged if it has a run of
// '#' or a printf "%d" / "%0Nd"; otherwise ".####" goes in before the file
// name's extension ("out/gull.exr" -> "out/gull.####.exr").
std::string with_frame_placeholder(const std::string& pattern);

// Every '#' run becomes the frame number zero-padded to the run's length, and
// "%0Nd" / "%d" print it as printf would: "frame.####.exr", 7 ->
// "frame.0007.exr". A frame wider than the padding keeps all its digits.
std::string expand_pattern(const std::string& pattern, int frame);

// "exr", "png", "tif" or "jpg" from the extension (case-insensitive; .tiff and
// .jpeg too), nullopt for anything else.
std::optional<std::string> output_format(const std::string& path);

struct FrameSpecError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A frame selection: comma-separated items, each "7", "1-120" or "1-120x4"
// (every 4th frame from 1). Spaces around items are allowed. Returns the
// frames sorted, each once. Throws FrameSpecError for malformed text,
// reversed ranges, a step of 0, numbers that overflow and frames outside the
// clip's [first, last].
std::vector<int> parse_frame_spec(const std::string& spec, int first, int last);

}  // namespace wingbeat::image
