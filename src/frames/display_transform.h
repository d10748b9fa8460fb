// The display and view transform that turns scene-linear film values into the
// encoded values of an 8- or 16-bit file (PNG, TIFF, JPEG, the GIF preview).
// EXR never goes through it: it stays scene-linear.
//
// The built-in "standard" view of the project's own config is the exact sRGB
// curve of frames/srgb.h (so its bytes stay what they were before colour
// management); every other view, and any view of a studio's config, is an
// OpenColorIO processor from the config's scene_linear role to the display.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace wingbeat::image {

struct DisplayTransformError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct DisplayChoice {
  // Empty: the project's config (share/ocio/config.ocio).
  std::string config_path;
  // Empty: the config's default view of its default display.
  std::string view;
  std::string look;  // empty: none
};

class DisplayTransform {
 public:
  // The exact sRGB curve ("standard" of the project config).
  DisplayTransform();
  ~DisplayTransform();
  DisplayTransform(DisplayTransform&&) noexcept;
  DisplayTransform& operator=(DisplayTransform&&) noexcept;

  // Throws DisplayTransformError for a config that does not load, or a view
  // or look the config does not have (the message lists those it has).
  static DisplayTransform make(const DisplayChoice& choice);

  // Linear RGB in place -> encoded display values, not yet clamped.
  void apply(float* rgb, std::size_t pixels) const;
  bool exact_srgb() const { return !impl_; }
  // "sRGB / filmic (config: ...)", for messages.
  const std::string& description() const { return description_; }
  // "sRGB / filmic", "sRGB / filmic + plus one stop": the display, view and
  // look without the config's path, as a frame records it.
  const std::string& view_name() const { return view_name_; }
  // What the transform does to a pixel, as text: the built-in curve's name,
  // or OpenColorIO's cache ID of the processor, which hashes its operators'
  // values (a LUT's entries, a matrix, an exponent), so an edited config or
  // LUT file changes it and a moved or re-commented one does not. Frames
  // carry it in their hash (app/frame_check.h).
  const std::string& identity() const { return identity_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string description_ = "sRGB / standard (built-in)";
  std::string view_name_ = "sRGB / standard";
  std::string identity_ = "built-in sRGB curve (IEC 61966-2-1)";
};

// The project's own config file: next to the binary
// (<exe dir>/../share/wingbeat/ocio/config.ocio) or in the source tree.
std::string project_ocio_config();

}  // namespace wingbeat::image
