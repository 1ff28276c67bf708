// The closed loop of docs/keystone.md: the frame a projector shows, drawn by our
// rasteriser through the site's frustum and a keystone matrix, and the image that frame
// makes on the window plane when the physical projector (ProjectorModel) throws it
// there, sampled as by a camera looking straight at the table. On it, a regular grid of
// dots is found again (sub-pixel centroids) and measured in millimetres.
#pragma once

#include <vector>

#include <projection/landing.h>
#include <projection/matrix.h>
#include <projection/projector.h>
#include <projection/viewing.h>
#include <scene/mesh.h>

namespace scene {

using projection::dmat4;
using projection::dvec2;
using projection::dvec3;

// A one-channel image in [0, 1], rows bottom-up (GL window coordinates): pixel (i, j)
// covers [i, i + 1] x [j, j + 1].
struct GrayImage {
  int width = 0, height = 0;
  std::vector<float> values;
  float at(int i, int j) const { return values[static_cast<size_t>(j) * width + i]; }
  // Bilinear between pixel centres, 0 outside the image.
  float sample(const dvec2& pixel) const;
  // As RGBA8 (grey), rows bottom-up (scene/image_io.h writes them).
  std::vector<uint8_t> toRgba8() const;
};

// The paper's check: equidistant dots on the window, the same spacing across and down,
// as many as fit with a margin of at least one spacing at every edge, centred.
struct DotPattern {
  double spacingFraction = 0.125; // spacing as a fraction of the window's shorter side
  double radiusFraction = 0.2;    // dot radius as a fraction of the spacing
};

struct PatternMesh {
  Mesh mesh;               // discs, world coordinates
  std::vector<dvec2> dots; // window NDC of each dot's centre as the eye sees it, row by row
  int columns = 0, rows = 0;
  double spacing = 0.0; // metres, on the window
  double radius = 0.0;  // metres, on the window
};

// The discs lie 1e-4 d behind the window plane, so that no rounding puts them in front
// of the near plane; each dot's window position is where the eye sees its centre,
// computed exactly.
PatternMesh dotPattern(const projection::Viewing& v, const DotPattern& pattern = {});

// The frame: the mesh in white on black, drawn by our rasteriser with clipFromWorld
// (K F T), no depth test, at the given resolution: drawn at `supersampling` times the
// resolution on each axis (less where that would pass the rasteriser's largest target)
// and averaged down, so that a dot's edge pixels hold its coverage, as a projector
// showing an anti-aliased pattern would.
GrayImage renderFrame(const Mesh& mesh, const dmat4& clipFromWorld, glm::ivec2 resolution,
                      int supersampling = 4);

// The window as the projector lights it: pixel (i, j) of a width x height image covers
// the window NDC square of its size, and holds the frame sampled at the projector pixel
// whose light passes through its centre (0 where no light of the image reaches).
GrayImage simulateWindow(const GrayImage& frame, const projection::Viewing& v,
                         const projection::ProjectorModel& p, int width, int height);

struct DotMeasure {
  dvec2 expected{0.0}; // window NDC
  dvec2 measured{0.0}; // the centroid found, window NDC
  double errorMm = 0.0, errorPx = 0.0;
  bool found = false;
};

struct PatternMeasure {
  std::vector<DotMeasure> dots; // row by row
  size_t missing = 0;           // dots not found where K puts them (not shown, or off the image)
  double maxMm = 0.0, meanMm = 0.0, maxPx = 0.0;
  // Neighbour distances along rows and columns against the pattern's spacing, in mm.
  double spacingMaxDeviationMm = 0.0;
  double spacingRelative = 0.0; // the same, as a fraction of the spacing
  // Largest distance of a dot from the least-squares line of its row or column, mm.
  double straightnessMm = 0.0;
};

// Finds each dot in the simulated window image: the intensity-weighted centroid inside
// a circle of 2.5 radii around the point where K lands the dot's centre
// (projection::landingOf), and compares it with where the dot belongs.
PatternMeasure measurePattern(const GrayImage& window, const PatternMesh& pattern, const dmat4& K,
                              const projection::Viewing& v, const projection::ProjectorModel& p);

} // namespace scene
