// A frame's compositing passes in the form the EXR writer takes them: the
// Cryptomatte layers from the film's ranked coverage, and the camera as
// header matrices (docs/compositing.md).
#pragma once

#include <string>
#include <vector>

#include "frames/frame_image.h"
#include "frames/frame_metadata.h"
#include "render/camera.h"
#include "render/compositing_film.h"

namespace wingbeat::render {

// "CryptoObject": one ID per bird, hashed from its name (bird_names[bird]);
// "CryptoMaterial": one per rig part ("Body", "LeftArm2", ...), the same for
// every bird, so one name picks that part of all of them.
std::vector<image::CryptomatteLayer> cryptomatte_layers(const CompositingFilm& film,
                                                        const std::vector<std::string>& bird_names);

// The horizontal film back written with the camera: 36 mm, so the focal length
// reads as a full-frame lens (the renderer itself has only a field of view).
inline constexpr double kFilmBackMm = 36.0;
// The clip range written: wingbeat traces primary rays from the eye to any
// distance; a compositor's camera needs a finite near plane and far plane.
inline constexpr float kClipNear = 0.01f, kClipFar = 1e5f;

// OpenEXR's worldToCamera (camera space left-handed: +x right, +y up, +z the
// view direction) and worldToNDC ((0, 0) the top-left, (1, 1) the bottom-right
// corner of the display window, after the homogeneous divide), row vectors.
image::CameraHeader camera_header(const Camera& camera);

}  // namespace wingbeat::render
