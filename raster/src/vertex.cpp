// vertex: the viewport, and the perspective divide, viewport transform and snap of one
// vertex (the clipper's; vertex-inl.h does the same for the submitted vertices in SIMD).
#include <algorithm>
#include <cmath>

#include "stages.h"

namespace raster::detail {

Viewport makeViewport(int width, int height) {
  Viewport vp;
  vp.width = width;
  vp.height = height;
  // Window x = (x/w + 1) width / 2 stays in [-kGuardPixels, width + kGuardPixels]
  // when |x| <= (1 + 2 kGuardPixels / width) w.
  vp.guardX = 1.0f + 2.0f * kGuardPixels / static_cast<float>(width);
  vp.guardY = 1.0f + 2.0f * kGuardPixels / static_cast<float>(height);
  return vp;
}

namespace {

// Rounds to the nearest integer, ties to even, as std::nearbyint does in the default
// rounding mode, without a library call on baseline x86-64: adding 1.5 * 2^52 pushes
// the fraction out of the mantissa. Exact for |v| <= 2^23, which the clamp ensures.
int32_t snap(double v) {
  constexpr double kLimit = 8388608.0; // 2^23 sub-pixels: the guard band's bound (raster.md)
  const double c = std::clamp(v, -kLimit, kLimit);
  return static_cast<int32_t>((c + kRoundShift) - kRoundShift);
}

} // namespace

WindowVertex toWindow(const glm::vec4& clip, const Viewport& vp) {
  const glm::dvec4 c(clip);
  WindowVertex v;
  v.invW = 1.0 / c.w;
  const double wx = (c.x * v.invW + 1.0) * (0.5 * vp.width);
  const double wy = (c.y * v.invW + 1.0) * (0.5 * vp.height);
  v.z = (c.z * v.invW + 1.0) * 0.5;
  v.XY = glm::i32vec2(snap(wx * kSubPixels), snap(wy * kSubPixels));
  return v;
}

} // namespace raster::detail
