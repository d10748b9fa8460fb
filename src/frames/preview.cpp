#include "frames/preview.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "frames/atomic_file.h"
#include "frames/frame_pattern.h"
#include "frames/gif_delays.h"
#include "frames/srgb.h"
#include "frames/write_error.h"

namespace wingbeat::image {
namespace fs = std::filesystem;
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  std::string tail = s.substr(s.size() - suffix.size());
  std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return tail == suffix;
}

bool have_ffmpeg() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

Preview::Preview(std::string path, double fps, int max_width)
    : path_(std::move(path)), fps_(fps), max_width_(max_width) {}

void Preview::check(const std::string& path) {
  if (ends_with(path, ".gif")) return;
  if (ends_with(path, ".mp4")) {
    if (!have_ffmpeg())
      throw PreviewError("--preview " + path +
                         ": writing .mp4 needs ffmpeg, which is not installed (apt-get install ffmpeg), "
                         "or ask for a .gif");
    return;
  }
  throw PreviewError("--preview " + path + ": expected a .gif or .mp4 file");
}

std::uint64_t Preview::bytes_per_frame(int width, int height, int max_width) {
  const double s = std::min(1.0, double(max_width) / width);
  return std::uint64_t(std::max(1.0, width * s)) * std::uint64_t(std::max(1.0, height * s)) * 3;
}

void Preview::add(const FrameImage& frame) {
  const double s = std::min(1.0, double(max_width_) / frame.width);
  const int w = std::max(1, int(frame.width * s)), h = std::max(1, int(frame.height * s));
  if (frames_.empty()) width_ = w, height_ = h;
  OIIO::ImageBuf src(OIIO::ImageSpec(frame.width, frame.height, 4, OIIO::TypeDesc::FLOAT));
  std::memcpy(src.localpixels(), frame.rgba.data(), frame.rgba.size() * sizeof(float));
  OIIO::ImageBuf small = OIIO::ImageBufAlgo::resize(src, "", 0, OIIO::ROI(0, width_, 0, height_));
  const size_t n = size_t(width_) * height_;
  std::vector<float> linear(n * 3);
  const float* px = static_cast<const float*>(small.localpixels());
  for (size_t i = 0; i < n; ++i) {
    // Over a mid grey where the frame is transparent (premultiplied colour).
    const float a = std::clamp(px[4 * i + 3], 0.0f, 1.0f);
    for (size_t c = 0; c < 3; ++c) linear[3 * i + c] = px[4 * i + c] + (1 - a) * 0.18f;
  }
  if (display_) {
    display_->apply(linear.data(), n);
  } else {
    for (float& v : linear) v = srgb_encode(v);
  }
  std::vector<unsigned char> rgb(n * 3);
  for (size_t i = 0; i < n * 3; ++i) rgb[i] = quantize8(linear[i]);
  frames_.push_back(std::move(rgb));
}

void Preview::finish() {
  if (frames_.empty()) return;
  if (ends_with(path_, ".mp4")) {
    // ffmpeg reads numbered PNGs from a private folder and writes H.264.
    const fs::path dir = fs::temp_directory_path() / ("wingbeat-preview-" + std::to_string(getpid()));
    fs::create_directories(dir);
    auto cleanup = [&] { std::error_code ec; fs::remove_all(dir, ec); };
    for (size_t i = 0; i < frames_.size(); ++i) {
      auto out = OIIO::ImageOutput::create("png");
      const std::string f = (dir / expand_pattern("f.#####.png", int(i))).string();
      if (!out || !out->open(f, OIIO::ImageSpec(width_, height_, 3, OIIO::TypeDesc::UINT8)) ||
          !out->write_image(OIIO::TypeDesc::UINT8, frames_[i].data())) {
        cleanup();
        throw WriteError(path_ + ": could not write the preview's frames");
      }
      out->close();
    }
    write_atomically(path_, [&](const std::string& temp, int) {
      const std::string cmd = "ffmpeg -y -loglevel error -framerate " + std::to_string(fps_) + " -i " +
                              quoted((dir / "f.%05d.png").string()) +
                              " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -pix_fmt yuv420p -f mp4 " + quoted(temp);
      if (std::system(cmd.c_str()) != 0) throw WriteError(path_ + ": ffmpeg failed to encode the preview");
    });
    cleanup();
    return;
  }
  write_atomically(path_, [&](const std::string& temp, int) {
    auto out = OIIO::ImageOutput::create("gif");
    if (!out) throw WriteError(path_ + ": OpenImageIO cannot write GIF");
    OIIO::ImageSpec spec(width_, height_, 3, OIIO::TypeDesc::UINT8);
    // GIF stores delays in hundredths of a second; OIIO takes the rate.
    const int rate[2] = {static_cast<int>(std::lround(fps_ * 1000)), 1000};
    spec.attribute("FramesPerSecond", OIIO::TypeRational, rate);
    spec.attribute("gif:LoopCount", 0);
    std::vector<OIIO::ImageSpec> specs(frames_.size(), spec);
    if (!out->open(temp, int(specs.size()), specs.data()))
      throw WriteError(path_ + ": " + out->geterror());
    for (size_t i = 0; i < frames_.size(); ++i) {
      if (i > 0 && !out->open(temp, spec, OIIO::ImageOutput::AppendSubimage))
        throw WriteError(path_ + ": " + out->geterror());
      if (!out->write_image(OIIO::TypeDesc::UINT8, frames_[i].data()))
        throw WriteError(path_ + ": " + out->geterror());
    }
    if (!out->close()) throw WriteError(path_ + ": " + out->geterror());
    // OIIO gives every frame round-down(100/fps) cs; each gets its own.
    set_gif_delays(temp, gif_delays_cs(fps_, static_cast<int>(frames_.size())));
  });
}

}  // namespace wingbeat::image
