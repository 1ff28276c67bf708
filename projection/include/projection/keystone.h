// Keystone correction: the post-projection matrix K of section 3.1 (eq. 13-14),
// loaded first on OpenGL's projection stack, so clip = K * frustum * T * world.
//
// K acts on clip coordinates (x, y, z, w). Its x, y and w rows hold a 2D homography M
// from window NDC (where the eye's image lies, see viewing.h) to projector NDC (where
// that image must be drawn so the projector puts it back on the window). Its z row is
// a choice (ZRow) that decides what happens to depth; see docs/projection.md.
//
// g(q) = w'/w, the factor by which K scales w at window NDC q, must be > 0 over the
// whole projector viewport; computeKeystone rejects a set-up where it is not.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <projection/matrix.h>
#include <projection/projector.h>
#include <projection/viewing.h>

namespace projection {

enum class KeystoneMode {
  None,         // K = identity
  PaperPrinted, // eq. 14 exactly as printed, read with column vectors (sin a in row 2, col 4)
  Paper,        // eq. 14 corrected (sin a in row 4, col 2), units normalised so (13) holds in NDC
  Exact,        // the homography from the projector's pose, lens and resolution onto the window
};

enum class ZRow {
  Paper,      // [0 0 1 0], as in eq. 14: depth divided by g per pixel
  Normalised, // [0 0 c 0], c = min g over the viewport: nothing clipped, near plane moves
  NearExact,  // c [0 0 1 1] - (w' row): the near plane stays exactly at NDC z = -1
};

std::string_view toString(KeystoneMode m);
std::string_view toString(ZRow z);
std::optional<KeystoneMode> parseKeystoneMode(std::string_view s);
std::optional<ZRow> parseZRow(std::string_view s);

// The z row each mode uses unless told otherwise.
ZRow defaultZRow(KeystoneMode m);

// The paper's parameters D and alpha read off the projector's pose.
struct PaperParameters {
  double D = 0.0;     // projector position to where its optical axis meets the window plane, m
  double alpha = 0.0; // vertical tilt, radians; sin(alpha) = u . axis
  double sinAlpha = 0.0, cosAlpha = 1.0;
  double horizontalTilt = 0.0; // h . axis; the paper assumes 0
  // The projector's roll about its axis, radians: the signed angle from the window's h to
  // the projector's image right, about the axis; the paper assumes 0 (image rows along h).
  double roll = 0.0;
  dvec2 lensShift{0.0};  // the paper assumes (0, 0)
  dvec3 axisHit{0.0};    // where the optical axis meets the window plane
  dvec2 axisHitNdc{0.0}; // its window NDC; the paper assumes (0, 0)
  double Dn = 0.0;       // D in the unit of window NDC y: Dn = 2 D / height
  double scaleX = 1.0;   // (width/2) / (projector image half-width at distance D)
  double scaleY = 1.0;   // (height/2) / (projector image half-height at distance D)
};

// What K does to depth, over the projector viewport (extremes occur at its corners: g is
// 1 / (an affine function of projector NDC), the rest monotonic in g along each row).
// "Distances" are eye-space depths along -n (the frustum's own measure), in metres;
// +infinity when nothing limits depth on that side.
struct DepthEffect {
  double gMin = 1.0, gMax = 1.0;                 // g = w'/w
  double nearNdcMin = -1.0, nearNdcMax = -1.0;   // where the frustum's near plane lands in NDC z
  double farNdcMin = 1.0, farNdcMax = 1.0;       // where its far plane lands
  double rangeUsedMin = 1.0, rangeUsedMax = 1.0; // share of [-1, 1] that [near, far] spans
  double effectiveNearMin = 0.0, effectiveNearMax = 0.0; // what is clipped as near after K
  double effectiveFarMin = 0.0, effectiveFarMax = 0.0;   // ... and as far
  bool orderingKept = true;                              // per pixel, nearer stays nearer
  bool clipsKeptGeometry = false; // near or far lands outside [-1, 1]: K clips what the
                                  // undistorted frustum keeps
};

struct Keystone {
  KeystoneMode mode = KeystoneMode::None;
  ZRow zRow = ZRow::Paper;
  dmat4 matrix{1.0};
  std::optional<PaperParameters> paper; // set for Paper and PaperPrinted
  DepthEffect depth;
};

// Eq. 14 exactly as printed: rows [D 0 0 0], [0 D cos a 0 sin a], [0 0 1 0], [0 0 0 D].
dmat4 paperPrintedMatrix(double D, double alpha);
// Eq. 14 as (13) needs it: rows [D 0 0 0], [0 D cos a 0 0], [0 0 1 0], [0 sin a 0 D].
// Exact for x, y in the same unit as D.
dmat4 paperCorrectedMatrix(double D, double alpha);

// The paper-printed mode's two faults one at a time (docs/projection.md, 3.1 and 3.2), for
// rtb keystone to show apart: eq. 14's printed layout with the units normalised (Dn, then
// the scale to the projector's image), and the corrected layout with D in metres, unscaled.
// (Both fixed is the Paper mode; neither is PaperPrinted.)
dmat4 paperPrintedScaled(const PaperParameters& pp);
dmat4 paperCorrectedUnscaled(const PaperParameters& pp);

// D, alpha and the unit normalisation for the given projector and window. Throws
// SetupError when the projector is not on the viewer's side of the window plane or
// its optical axis does not meet that plane.
PaperParameters paperParameters(const Viewing& v, const ProjectorModel& p);

// The homography from projector NDC to window NDC (homogeneous, 3x3, acting on
// (x, y, 1)), scaled so that its last row gives 1 at the projector's image centre.
// Throws SetupError when the projector is not on the viewer's side of the plane or
// any corner of its image never reaches the plane.
dmat3 windowNdcFromProjectorNdc(const Viewing& v, const ProjectorModel& p);

// Checks that K is a usable keystone matrix for the viewing and measures its effect
// on depth: z must not feed x, y or w; the x, y, w part must be invertible; w' > 0 over
// the whole viewport; the z row must keep per-pixel ordering. Throws SetupError
// naming `field` otherwise.
DepthEffect analyseKeystone(const dmat4& K, const Viewing& v, const std::string& field);

// What K does to depth at one projector pixel (projector NDC p): DepthEffect's
// quantities there. Empty where w' <= 0.
struct DepthAt {
  double g = 1.0;                                 // w'/w
  double nearNdc = -1.0, farNdc = 1.0;            // where the frustum's near and far planes land
  double rangeUsed = 1.0;                         // 0.5 (farNdc - nearNdc)
  double effectiveNear = 0.0, effectiveFar = 0.0; // distances clipped as near and far after K
  bool clipsKept = false;                         // near or far lands outside [-1, 1]
};
std::optional<DepthAt> depthAt(const dmat4& K, const Viewing& v, const dvec2& projectorNdc);

// K with its z row replaced as `zRow` says (its x, y and w rows unchanged). Throws
// SetupError naming `field` when K is not usable (analyseKeystone).
dmat4 withZRow(dmat4 K, ZRow zRow, const Viewing& v, const std::string& field);

// Builds K. `projector` may be null only for KeystoneMode::None. `zRow` defaults to
// defaultZRow(mode); PaperPrinted takes only its own row. Throws SetupError.
Keystone computeKeystone(KeystoneMode mode, std::optional<ZRow> zRow, const Viewing& v,
                         const ProjectorModel* projector);

} // namespace projection
