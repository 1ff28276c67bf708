// vertex: object space -> clip space, user-plane distances and outcodes, per vertex.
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
  constexpr double kShift = 6755399441055744.0; // 1.5 * 2^52
  const double c = std::clamp(v, -kLimit, kLimit);
  return static_cast<int32_t>((c + kShift) - kShift);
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

void transformVertices(const DrawCall& draw, const Viewport& vp, size_t first, size_t last,
                       TransformedVertices& out) {
  const glm::mat4 m(draw.clipFromObject);
  // User planes in object space: dot(plane, eyeFromObject p) = dot(plane * eyeFromObject, p).
  glm::vec4 planes[kMaxClipPlanes];
  for (int i = 0; i < kMaxClipPlanes; ++i)
    planes[i] = glm::vec4(draw.clipPlanes[i] * draw.eyeFromObject);

  for (size_t v = first; v < last; ++v) {
    const glm::vec3 p = draw.positions[v];
    const glm::vec4 c = m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3];
    out.clip[v] = c;
    uint32_t code = 0;
    code |= (c.x < -vp.guardX * c.w) ? kGuardLeft : 0u;
    code |= (c.x > vp.guardX * c.w) ? kGuardRight : 0u;
    code |= (c.y < -vp.guardY * c.w) ? kGuardBottom : 0u;
    code |= (c.y > vp.guardY * c.w) ? kGuardTop : 0u;
    code |= (c.z < -c.w) ? kNear : 0u;
    code |= (c.z > c.w) ? kFar : 0u;
    code |= !(c.w >= kMinW) ? kPositiveW : 0u; // also catches a NaN w
    for (int i = 0; i < kMaxClipPlanes && draw.clipPlaneMask; ++i) {
      if (!(draw.clipPlaneMask & (1u << i))) {
        out.planeDistances[v * kMaxClipPlanes + i] = 0.0f; // a disabled plane: 0, as ever
        continue;
      }
      const glm::vec4& pl = planes[i];
      const float d = pl.x * p.x + pl.y * p.y + pl.z * p.z + pl.w;
      out.planeDistances[v * kMaxClipPlanes + i] = d;
      code |= !(d >= 0.0f) ? (1u << (kFirstUserPlane + i)) : 0u;
    }
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z) || !std::isfinite(c.w))
      code |= kNotFinite;
    out.outcodes[v] = code;
    if (code == 0) {
      const WindowVertex w = toWindow(c, vp);
      out.windowXY[v] = w.XY;
      out.windowZW[v] = glm::dvec2(w.z, w.invW);
    }
  }
}

} // namespace raster::detail
