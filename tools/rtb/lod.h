// rtb lod: adaptive detail measured (paper section 3.2; docs/adaptive.md). The outer
// layer at the levels of its progressive chain, textured three ways and seen through the
// window from three gallery eyes: (a) the full mesh textured from the photographs (the
// reference), (b) a level with the coordinates the decimater carried along, (c) the level
// re-projected from the focal points. Image quality of (b) and (c) against (a), the
// fraction of the object's pixels whose texel is photograph background, each level's
// frame time for the whole scene, the level chosen for a target frame rate, and the
// cameras recovered from perturbed ones by silhouette calibration.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <rtb/render.h>

#include <reference/image.h>
#include <scene/frame.h>
#include <scene/lod.h>

namespace rtb {

// The eyes of the study: the site's own, and the same eye turned by +120 and -120 degrees
// about the window normal through the window centre (the same gallery ring and height).
struct StudyEye {
  std::string name;
  glm::dvec3 eye;
};
std::vector<StudyEye> studyEyes(const projection::Site& site);

// The outer layer alone, seen from `eye` through the window (no keystone), whole (no
// peel), at `width` x `height`, drawn as `mesh` with its texture coordinates.
scene::FrameSpec outerLayerView(const scene::FrameSpec& frame, const glm::dvec3& eye, int width,
                                int height, const scene::TexturedMesh& mesh);

// Per pixel of an image of outerLayerView: 1 where the object is drawn and the texel its
// texture coordinate falls in (nearest, level 0) is the photographs' backdrop
// (kPhotoBackground), else 0. The coordinate is interpolated at the pixel centre from the
// triangle under it (the primitive id), by the ray from the eye.
std::vector<uint8_t> backgroundTexels(const scene::FrameSpec& view, const reference::Image& image,
                                      const scene::TexturedMesh& mesh,
                                      const std::vector<uint32_t>& photographs);

// One level from one eye.
struct LevelQuality {
  double psnrCarried = 0, psnrReprojected = 0; // dB, +inf where equal to (a)
  double ssimCarried = 0, ssimReprojected = 0;
  double backgroundCarried = 0, backgroundReprojected = 0; // fractions of the object's pixels
};

// (b) and (c) of a level against (a), over the object's pixels (drawn in either image).
LevelQuality measureLevel(const scene::FrameSpec& frame, const glm::dvec3& eye, int width,
                          int height, const reference::Image& full,
                          const scene::TexturedMesh& carried,
                          const scene::TexturedMesh& reprojected);

struct LodRequest {
  FrameRequest frame;     // the scene (the phantom's); its site and size for the timings
  double targetFps = 0.0; // 0: 23 (the paper's rate)
  std::string outDir = "out/lod";
  // A camera file (cameras.toml of rtb phantom): the cameras the levels are re-projected
  // with and the calibration starts from; empty: the true ones, and for the calibration
  // the true ones perturbed (scene::perturbCameras, seed 1).
  std::string cameras;
  bool calibrate = true;
};

struct LodResult {
  nlohmann::ordered_json report; // the --json document
  std::string summary;
};

// Measures and writes into outDir: lod.json, lod.csv, lod.md (the table), lod_plot.svg and
// .png, fig7_views.png, levels_<eye>.png ((a), (b), (c) side by side at five levels),
// background_<eye>.png. Throws projection::InputError for bad input (nothing written).
LodResult runLod(const LodRequest& request);

} // namespace rtb
