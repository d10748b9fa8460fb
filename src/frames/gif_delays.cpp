#include "frames/gif_delays.h"

#include <gif_lib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "frames/write_error.h"

namespace wingbeat::image {
namespace {

constexpr double kFastestGifFps = 50;  // 2 cs, the shortest delay browsers honour

struct GifReader {
  GifFileType* gif = nullptr;
  ~GifReader() {
    int error = 0;
    if (gif) DGifCloseFile(gif, &error);
  }
};

// The whole GIF in memory (giflib's slurp), or WriteError.
void slurp(const std::string& path, GifReader& in) {
  int error = 0;
  in.gif = DGifOpenFileName(path.c_str(), &error);
  if (!in.gif) throw WriteError(path + ": cannot read the GIF back: " + GifErrorString(error));
  if (DGifSlurp(in.gif) != GIF_OK)
    throw WriteError(path + ": cannot read the GIF back: " + GifErrorString(in.gif->Error));
}

}  // namespace

std::vector<int> gif_delays_cs(double fps, int frames) {
  const double rate = std::min(fps, kFastestGifFps);
  std::vector<int> delays;
  for (int i = 0; i < frames; ++i)
    delays.push_back(
        static_cast<int>(std::lround(100.0 * (i + 1) / rate) - std::lround(100.0 * i / rate)));
  return delays;
}

void set_gif_delays(const std::string& path, const std::vector<int>& delays_cs) {
  GifReader in;
  slurp(path, in);
  GifFileType* g = in.gif;
  for (int i = 0; i < g->ImageCount; ++i) {
    GraphicsControlBlock gcb{DISPOSAL_UNSPECIFIED, false, 0, NO_TRANSPARENT_COLOR};
    DGifSavedExtensionToGCB(g, i, &gcb);  // keeps the frame's disposal and transparency
    gcb.DelayTime = delays_cs.at(static_cast<std::size_t>(i));
    if (EGifGCBToSavedExtension(&gcb, g, i) != GIF_OK)
      throw WriteError(path + ": cannot set the GIF's frame delays");
  }
  // Written over the file read: the slurp holds all of it in memory. (The
  // caller's file is the temporary of an atomic write.)
  int error = 0;
  GifFileType* out = EGifOpenFileName(path.c_str(), false, &error);
  if (!out) throw WriteError(path + ": " + GifErrorString(error));
  out->SWidth = g->SWidth;
  out->SHeight = g->SHeight;
  out->SColorResolution = g->SColorResolution;
  out->SBackGroundColor = g->SBackGroundColor;
  // EGifSpew hands this to EGifPutScreenDesc, which keeps its own copy (and
  // frees it on close): the reader's map is lent, not copied.
  out->SColorMap = g->SColorMap;
  // GifMakeSavedImage copies the extension list of an image shallowly: its
  // Bytes stay the reader's (Debian's 5.2.1 also zeroes the count). The list
  // itself is freed, not its Bytes, and replaced by deep copies, so that the
  // writer and the reader each free only their own.
  const auto copy_extensions = [](int count, const ExtensionBlock* from, int& to_count,
                                  ExtensionBlock*& to) {
    for (int k = 0; k < count; ++k)
      GifAddExtensionBlock(&to_count, &to, from[k].Function, from[k].ByteCount, from[k].Bytes);
  };
  for (int i = 0; i < g->ImageCount; ++i) {
    const SavedImage& from = g->SavedImages[i];
    SavedImage* to = GifMakeSavedImage(out, &from);
    if (!to) {
      EGifCloseFile(out, &error);
      throw WriteError(path + ": out of memory while setting the GIF's frame delays");
    }
    std::free(to->ExtensionBlocks);
    to->ExtensionBlockCount = 0;
    to->ExtensionBlocks = nullptr;
    copy_extensions(from.ExtensionBlockCount, from.ExtensionBlocks, to->ExtensionBlockCount,
                    to->ExtensionBlocks);
  }
  copy_extensions(g->ExtensionBlockCount, g->ExtensionBlocks, out->ExtensionBlockCount,
                  out->ExtensionBlocks);
  // EGifSpew closes `out` but leaves its images to the caller (giflib 5.2).
  SavedImage* images = out->SavedImages;
  const int image_count = out->ImageCount;
  const bool ok = EGifSpew(out) == GIF_OK;
  for (int i = 0; i < image_count; ++i) {
    SavedImage& im = images[i];
    if (im.ImageDesc.ColorMap) GifFreeMapObject(im.ImageDesc.ColorMap);
    std::free(im.RasterBits);
    GifFreeExtensions(&im.ExtensionBlockCount, &im.ExtensionBlocks);
  }
  std::free(images);
  if (!ok) throw WriteError(path + ": cannot write the GIF with its frame delays");
}

std::vector<int> read_gif_delays(const std::string& path) {
  GifReader in;
  slurp(path, in);
  std::vector<int> delays;
  for (int i = 0; i < in.gif->ImageCount; ++i) {
    GraphicsControlBlock gcb{DISPOSAL_UNSPECIFIED, false, 0, NO_TRANSPARENT_COLOR};
    DGifSavedExtensionToGCB(in.gif, i, &gcb);
    delays.push_back(gcb.DelayTime);
  }
  return delays;
}

}  // namespace wingbeat::image
