// The tolerance rules of docs/crosscheck.md (after the Khronos conformance verifier):
// which pixels two renderers must agree on, and how closely.
//
// Coverage is decided analytically, in double, from the frame itself (the scene and the
// projection library's values) and never from any renderer's output:
//  * every triangle is transformed by keystone * frustum * T * model, clipped by the
//    near and far planes and its user planes, and projected to the window;
//  * a pixel whose centre lies within kEdgeBand pixels of a projected edge of a triangle
//    that may be the visible one there is PARTIAL: either answer is allowed;
//  * a pixel whose centre is inside the front triangle by more than the band, with no
//    other candidate within the depth bounds, is FULL: both renderers must show that
//    triangle's primitive;
//  * a pixel no triangle comes within the band of is NONE: background in both.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <reference/image.h>
#include <scene/frame.h>

namespace reference {

// 1/256 pixel (the sub-pixel grid: a snapped vertex moves by at most sqrt(2)/512) plus
// 2^-10 pixel for the float arithmetic of the renderers' vertex transforms.
inline constexpr double kEdgeBand = 1.0 / 256.0 + 1.0 / 1024.0;
// Window-depth allowance for float arithmetic (16 float ulps at depth 1).
inline constexpr double kDepthFloat = 1.0 / (1 << 20);

enum class PixelClass : uint8_t { None, Full, Partial };

struct Coverage {
  int width = 0, height = 0;
  std::vector<PixelClass> cls;
  std::vector<uint32_t> prim;     // FULL: the primitive expected there
  std::vector<double> depthSlope; // FULL: |dz/dx| + |dz/dy| of that primitive's plane
  size_t count(PixelClass c) const;
};

// The analytic coverage of the frame.
Coverage classify(const scene::FrameSpec& frame);

// How close two renderers must be in depth on a FULL pixel of the given slope: the
// sub-pixel snap of each snapping renderer moves the depth plane by at most slope/512.
double depthBound(double slope, int snappingRenderers);

struct Mismatch {
  int x = 0, y = 0;
  PixelClass cls = PixelClass::None;
  uint32_t expected = 0, ours = 0, theirs = 0;
};

struct Comparison {
  std::string oracle; // the oracle's renderer string
  size_t pixels = 0, full = 0, none = 0, partial = 0;
  size_t fullMismatches = 0, noneMismatches = 0;
  std::vector<Mismatch> mismatches; // the first kMaxListed
  // Depth on FULL pixels where both show the expected primitive.
  size_t depthCompared = 0, depthOverBound = 0;
  double maxDepthError = 0.0, boundAtMax = 0.0; // the worst error relative to its bound
  double maxDepthRatio = 0.0;                   // max of error / bound
  // Colour (RGBA, in 1/255) on FULL and NONE pixels where both agree on coverage,
  // untextured and textured apart.
  size_t colorCompared = 0, colorOver1 = 0, colorOver2 = 0;
  int colorMax = 0;
  size_t texturedCompared = 0, texturedOver2 = 0, texturedOver8 = 0;
  int texturedMax = 0;
  double texturedMean = 0.0;

  // The rules (docs/crosscheck.md).
  bool coverageOk() const { return fullMismatches == 0 && noneMismatches == 0; }
  bool depthOk() const { return depthOverBound == 0; }
  bool colorOk() const;
  bool texturedOk() const;
  bool ok() const { return coverageOk() && depthOk() && colorOk() && texturedOk(); }
};

inline constexpr size_t kMaxListed = 20;
// Textured pixels (bilinear inside GL's MIPMAP_NEAREST level; level choice and filter
// weights may differ): at most this share above 8/255.
inline constexpr double kTexturedShareOver8 = 0.02;

// Compares `ours` with `oracle` by the rules; `snapping` = how many of the two snap
// vertices to the sub-pixel grid (2 for OpenGL, 1 for the ray caster).
Comparison compare(const scene::FrameSpec& frame, const Coverage& coverage, const Image& ours,
                   const Image& oracle, int snapping);

// The diff picture (RGBA, rows bottom-up): agreeing pixels as a dimmed grey of ours, PARTIAL in
// mid grey, FULL/NONE mismatches in red, depth over its bound in yellow, untextured colour
// above 2/255 in magenta, textured colour above 8/255 (counted against its budget) in cyan.
std::vector<uint8_t> diffImage(const Coverage& coverage, const Image& ours, const Image& oracle,
                               const scene::FrameSpec& frame, int snapping);

} // namespace reference
