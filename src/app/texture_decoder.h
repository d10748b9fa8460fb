// The glTF readers' image decoder: OpenImageIO (frames/image_decode) for the
// bytes, the sRGB curve for the values (glTF §3.9.2: baseColorTexture is
// sRGB-encoded; the renderer shades in linear RGB).
#pragma once

#include "gltf/gltf_mesh.h"

namespace wingbeat::app {

gltf::ImageDecoder texture_decoder();

}  // namespace wingbeat::app
