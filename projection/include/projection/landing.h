// Where the projector puts the image: the landing error of a keystone matrix.
//
// A point X of the window plane with window NDC q is drawn, in the frame the projector
// shows, at projector NDC p = (K F T X).xy / (K F T X).w (only K's x, y and w rows
// matter). The physical projector lights, from p, the point L(p) of the window plane
// (ProjectorModel::litPoint). The landing error of X is |L(p) - X| on the window, in
// millimetres, and |pixel(p) - pixel(p*)| in projector pixels, where p* is the
// projector NDC whose light does pass through X. The bound of docs/keystone.md: 0.5 mm
// and a quarter of a projector pixel everywhere on the window.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <projection/matrix.h>
#include <projection/projector.h>
#include <projection/viewing.h>

namespace projection {

inline constexpr double kLandingBoundMm = 0.5;
inline constexpr double kLandingBoundPx = 0.25;

struct LandingPoint {
  dvec2 q{0.0};        // window NDC
  dvec3 target{0.0};   // the window point
  dvec3 landed{0.0};   // where the projector puts it
  dvec2 drawnAt{0.0};  // projector pixel the frame draws it at
  dvec2 shouldBe{0.0}; // projector pixel whose light passes through target
  double errorMm = 0.0, errorPx = 0.0;
  bool shown = true; // drawnAt lies inside the projector image
};

struct LandingReport {
  size_t samples = 0; // window points the projector can light (the others are left out)
  size_t unlit = 0;   // window points outside the projector's image
  size_t lost = 0;    // of the samples, drawn outside the projector image (not shown at all)
  double maxMm = 0.0, meanMm = 0.0, maxPx = 0.0, meanPx = 0.0;
  LandingPoint worst; // largest error in mm (a lost point counts first)
  // Within both bounds at every sample, none lost, and at least one sample.
  bool withinBound() const {
    return samples > 0 && lost == 0 && maxMm <= kLandingBoundMm && maxPx <= kLandingBoundPx;
  }
};

// Where K puts window point q (K acts on clip = F T X, F T the viewing's matrices).
LandingPoint landingOf(const dmat4& K, const Viewing& v, const ProjectorModel& p, const dvec2& q);

// The grid of window points measureLanding samples by default (and litFraction of
// site.h counts).
inline constexpr int kLandingColumns = 129, kLandingRows = 97;

// landingOf over an n x m grid of window NDC covering [-1, 1]^2, edges included.
LandingReport measureLanding(const dmat4& K, const Viewing& v, const ProjectorModel& p,
                             int columns = kLandingColumns, int rows = kLandingRows);

// Depth under K at every pixel centre of the projector (rtb keystone's depth maps), per
// quantity of DepthAt: values row by row from the bottom, 0 where w' <= 0; ranges over the
// finite values only (an unbounded effective far is +infinity, left out of its range).
struct DepthSweep {
  struct Range {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  };
  int width = 0, height = 0;
  std::vector<double> g, effectiveNear, effectiveFar, rangeUsed, bitsLost; // bits: -log2(range)
  Range gRange, nearRange, farRange, rangeRange, bitsRange;
  size_t nonPositive = 0;    // pixels where w' <= 0
  size_t clipping = 0;       // pixels where the frustum's near or far lands outside [-1, 1]
  size_t farUnbounded = 0;   // pixels where nothing is clipped as far (effective far +inf)
  bool orderingKept = false; // K's z entry > 0 and w' > 0 at every pixel
};
DepthSweep depthSweep(const dmat4& K, const Viewing& v, const ProjectorModel& p);
// The share of the projector's pixel centres where nothing is clipped as far under K (the
// effective far distance unbounded): what rtb explain and rtb keystone both report.
double farUnboundedFraction(const dmat4& K, const Viewing& v, const ProjectorModel& p);

// How far apart on the window two eyes see the same points (parallax), in mm.
struct Parallax {
  double maxMm = 0.0, meanMm = 0.0;
};
Parallax parallaxOnWindow(const Viewing& v, const dvec3& eyeA, const dvec3& eyeB,
                          std::span<const dvec3> points);

} // namespace projection
