#include "render/compositing_passes.h"

#include "motion/rig.h"
#include "render/cryptomatte.h"

namespace wingbeat::render {
namespace {

image::CryptomatteLayer make_layer(const std::string& type,
                                   const std::vector<CompositingFilm::Ranked>& ranked, int ranks,
                                   const std::vector<std::string>& names) {
  image::CryptomatteLayer layer;
  layer.name = type;
  layer.key = cryptomatte_key(type);
  layer.manifest = cryptomatte_manifest(names);
  layer.ranks = ranks;
  std::vector<float> ids(names.size());
  for (size_t i = 0; i < names.size(); ++i) ids[i] = cryptomatte_float(cryptomatte_hash(names[i]));
  layer.values.resize(2 * ranked.size());
  for (size_t i = 0; i < ranked.size(); ++i) {
    const CompositingFilm::Ranked& r = ranked[i];
    // No object in the sample: ID 0 (spec, "Hash"); its coverage is kept, so
    // a pixel's coverages sum to 1.
    layer.values[2 * i] =
        r.key >= 0 && !ids.empty() ? ids[static_cast<size_t>(r.key) % ids.size()] : 0.0f;
    layer.values[2 * i + 1] = r.coverage;
  }
  return layer;
}

}  // namespace

std::vector<image::CryptomatteLayer> cryptomatte_layers(
    const CompositingFilm& film, const std::vector<std::string>& bird_names) {
  std::vector<std::string> parts;
  for (motion::Part p : motion::kParts) parts.emplace_back(motion::part_name(p));
  return {make_layer("CryptoObject", film.objects(), film.ranks(), bird_names),
          make_layer("CryptoMaterial", film.materials(), film.ranks(), parts)};
}

image::CameraHeader camera_header(const Camera& c) {
  image::CameraHeader h;
  // Row vectors: camera = (p − eye) · [right up forward].
  const glm::dvec3 axes[3] = {c.right, c.up, c.forward};
  std::array<double, 16> w2c{};
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) w2c[static_cast<size_t>(4 * i + j)] = axes[j][i];
    w2c[static_cast<size_t>(12 + j)] = -glm::dot(c.position, axes[j]);
  }
  w2c[15] = 1;
  // Camera to NDC, homogeneous: X = 0.5 z + 0.5 x / tx, Y = 0.5 z − 0.5 y / ty,
  // Z = 1 (so Z/W = 1/z), W = z; tx, ty the half extents of the film at z = 1
  // (Camera::project, divided by the width and height).
  const double tx = c.tan_half_fov * c.aspect, ty = c.tan_half_fov;
  std::array<double, 16> p{};
  p[0] = 0.5 / tx;   // x → X
  p[8] = 0.5;        // z → X
  p[5] = -0.5 / ty;  // y → Y
  p[9] = 0.5;        // z → Y
  p[14] = 1;         // 1 → Z
  p[11] = 1;         // z → W
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double sum = 0;
      for (int k = 0; k < 4; ++k)
        sum += w2c[static_cast<size_t>(4 * i + k)] * p[static_cast<size_t>(4 * k + j)];
      h.world_to_ndc[static_cast<size_t>(4 * i + j)] = static_cast<float>(sum);
      h.world_to_camera[static_cast<size_t>(4 * i + j)] =
          static_cast<float>(w2c[static_cast<size_t>(4 * i + j)]);
    }
  h.focal_mm = static_cast<float>(kFilmBackMm / 2 / tx);
  h.aperture_mm[0] = static_cast<float>(kFilmBackMm);
  h.aperture_mm[1] = static_cast<float>(kFilmBackMm / c.aspect);
  h.clip[0] = kClipNear;
  h.clip[1] = kClipFar;
  return h;
}

}  // namespace wingbeat::render
