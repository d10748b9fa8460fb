#include "app/texture_decoder.h"

#include "frames/image_decode.h"
#include "frames/srgb.h"
#include "gltf/gltf_file.h"

namespace wingbeat::app {

gltf::ImageDecoder texture_decoder() {
  return [](const std::vector<unsigned char>& bytes) {
    image::DecodedImage img;
    try {
      img = image::decode_image(bytes);
    } catch (const image::DecodeError& e) {
      throw gltf::ImportError(std::string("baseColorTexture image: ") + e.what());
    }
    geometry::Texture tex;
    tex.width = img.width;
    tex.height = img.height;
    tex.texels.resize(img.rgb.size() / 3);
    for (std::size_t i = 0; i < tex.texels.size(); ++i)
      for (int c = 0; c < 3; ++c)
        tex.texels[i][c] = image::srgb_decode(img.rgb[i * 3 + static_cast<std::size_t>(c)]);
    return tex;
  };
}

}  // namespace wingbeat::app
