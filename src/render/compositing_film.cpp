#include "render/compositing_film.h"

#include <algorithm>
#include <array>

namespace wingbeat::render {
namespace {

// The spec's ranking pixel filter: the samples' weights summed per ID,
// normalised by the pixel's total weight, ranked by that coverage (ties by
// the smaller key, so the order never depends on anything but the samples).
// Every sample weighs the same here, as in the beauty's box average.
template <typename KeyOf>
void rank(std::span<const CompositingSample> samples, KeyOf key_of, int ranks,
          CompositingFilm::Ranked* out) {
  // Few IDs meet in one pixel; a flat list beats a map.
  std::array<CompositingFilm::Ranked, 32> found;
  int n = 0;
  for (const CompositingSample& s : samples) {
    const int key = key_of(s);
    int i = 0;
    while (i < n && found[static_cast<size_t>(i)].key != key) ++i;
    if (i == n) {
      if (n == static_cast<int>(found.size())) continue;  // past 32 IDs: too thin to matter
      found[static_cast<size_t>(n++)] = {key, 0.0f};
    }
    found[static_cast<size_t>(i)].coverage += 1.0f;
  }
  std::sort(found.begin(), found.begin() + n, [](const auto& a, const auto& b) {
    return a.coverage != b.coverage ? a.coverage > b.coverage : a.key < b.key;
  });
  const float inv = samples.empty() ? 0.0f : 1.0f / static_cast<float>(samples.size());
  for (int r = 0; r < ranks; ++r)
    out[r] = r < n ? CompositingFilm::Ranked{found[static_cast<size_t>(r)].key,
                                             found[static_cast<size_t>(r)].coverage * inv}
                   : CompositingFilm::Ranked{};
}

}  // namespace

CompositingFilm::CompositingFilm(int width, int height, int ranks, bool surfaces)
    : width_(width), ranks_(ranks) {
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  if (ranks > 0) {
    objects_.resize(n * static_cast<size_t>(ranks));
    materials_.resize(n * static_cast<size_t>(ranks));
  }
  if (surfaces) surfaces_.resize(n);
}

void CompositingFilm::store(int x, int y, std::span<const CompositingSample> samples) {
  const size_t idx = static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x);
  if (ranks_ > 0) {
    const size_t at = idx * static_cast<size_t>(ranks_);
    rank(
        samples, [](const CompositingSample& s) { return s.hit ? s.bird : -1; }, ranks_,
        &objects_[at]);
    rank(
        samples, [](const CompositingSample& s) { return s.hit && s.bird >= 0 ? s.part : -1; },
        ranks_, &materials_[at]);
  }
  if (!surfaces_.empty()) {
    // The nearest surface any sample saw, as the depth and normal AOVs keep it.
    const CompositingSample* nearest = nullptr;
    for (const CompositingSample& s : samples)
      if (s.hit && (!nearest || s.t < nearest->t)) nearest = &s;
    PixelSurface& p = surfaces_[idx];
    p = PixelSurface{};
    if (nearest) p = {true, nearest->bird, nearest->part, nearest->position, nearest->time};
  }
}

}  // namespace wingbeat::render
