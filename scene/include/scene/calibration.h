// The paper's editor automated (section 3.2): the photographs' cameras fitted so that the
// silhouette of the outer layer seen by each matches the silhouette in its photograph.
// The paper tuned focal points and image offsets by hand; here Nelder-Mead and
// Levenberg-Marquardt searches on how the two silhouettes differ (docs/adaptive.md).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <scene/mesh.h>
#include <scene/photographs.h>

namespace scene {

// How far an installer's first guess is off, at most: each focal point by 5 cm, each
// picture by 10 pixels and 3 % of its scale.
inline constexpr double kPerturbFocal = 0.05, kPerturbShiftPx = 10.0, kPerturbScale = 0.03;

// The cameras perturbed, deterministically from `seed`: each focal point moved by a
// random direction and a length within [0.5, 1] kPerturbFocal, each picture shifted by
// [0.5, 1] kPerturbShiftPx in a random direction and scaled by 1 +- [0.5, 1]
// kPerturbScale. Direction, up, field of view and rectangle are kept.
std::array<PhotoCamera, kPhotoViews>
perturbCameras(const std::array<PhotoCamera, kPhotoViews>& cameras, uint64_t seed);

// How finely a photograph's silhouette is known: kSilhouetteSamples^2 samples a pixel (a
// sensor integrates the light over its pixel's area; the samples keep where within it
// the edge ran, as a picture at four times the resolution would).
inline constexpr int kSilhouetteSamples = 4;

// The composite's silhouettes at their samples: for each texel of a picture's rectangle,
// bit kSilhouetteSamples * sy + sx set where the sample at ((sx + 0.5) / 4, (sy + 0.5) / 4)
// of the texel (from its bottom-left) sees `outer` (0 elsewhere); kCompositeSize^2, rows
// bottom-up. Our rasteriser at four times the pictures' resolution, back faces culled.
std::vector<uint16_t> silhouetteSamples(const Mesh& outer,
                                        const std::array<PhotoCamera, kPhotoViews>& cameras);

// One camera's fit, and how it compares with the camera the photograph was taken with.
struct CameraFit {
  std::string name;
  PhotoCamera fitted;
  double startFocalErrorMm = 0, startShiftErrorPx = 0, startScaleError = 0;
  double focalErrorMm = 0, shiftErrorPx = 0, scaleError = 0; // |fitted - truth|
  // Where the outer layer's vertices land in the picture, fitted against true: the RMS of
  // the displacement in pixels (what re-projection sees of the error).
  double startImageErrorPx = 0, imageErrorPx = 0;
  double startIou = 0, iou = 0; // the silhouettes seen by the camera against the photograph's
  int evaluations = 0;          // silhouettes drawn
};

// The pixels of a picture's rectangle (rows from the bottom of the rectangle) where the
// camera sees `outer`: our rasteriser, back faces culled, pixel centres.
std::vector<uint8_t> silhouetteOf(const Mesh& outer, const PhotoCamera& camera);

// Fits the focal point (3), the picture's shift (2) and scale (1) of `start`, its direction,
// up and field of view kept, to the photograph's silhouette of `outer` (the mesh
// photographed): `silhouettes`, the composite's mask (kCompositeSize^2, rows bottom-up, 1
// inside a silhouette), and `samples`, its silhouetteSamples(). The parameters: the focal
// point's offset, and the shift and scale on top of those that keep the image of the
// body's centre in place (a focal point moved sideways looks much like a picture moved).
// First Nelder-Mead on the count of pixels where the silhouettes differ, drawn from
// `coarse` (the decimated outer layer: fast), then on the full mesh: Levenberg-Marquardt
// where each pixel centre beside the photograph's boundary on the wrong side of the
// silhouette costs its distance to the projected contour edges; last both again against
// the samples, the silhouette drawn as finely (docs/adaptive.md). `truth`: the camera to
// compare with.
CameraFit fitCamera(const Mesh& outer, const Mesh& coarse, const std::vector<uint8_t>& silhouettes,
                    const std::vector<uint16_t>& samples, const PhotoCamera& start,
                    const PhotoCamera& truth);

struct CalibrationReport {
  std::array<CameraFit, kPhotoViews> cameras;
  double focalErrorMm = 0, shiftErrorPx = 0, imageErrorPx = 0; // the largest over the cameras
  double iou = 0;                                              // the smallest
};
CalibrationReport calibrateCameras(const Mesh& outer, const Mesh& coarse,
                                   const std::vector<uint8_t>& silhouettes,
                                   const std::vector<uint16_t>& samples,
                                   const std::array<PhotoCamera, kPhotoViews>& start,
                                   const std::array<PhotoCamera, kPhotoViews>& truth);

} // namespace scene
