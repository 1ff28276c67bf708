// setup: perspective divide, viewport transform, snapping to the sub-pixel grid,
// facing and culling, edge functions with the top-left rule, bounding box, and the
// screen-space planes of everything the later stages interpolate.
#include <algorithm>
#include <cmath>

#include "stages.h"

namespace raster::detail {
namespace {

// Floor division by 2^kSubPixelBits (arithmetic shift: C++20 defines >> of negatives).
int64_t floorDivSub(int64_t v) {
  return v >> kSubPixelBits;
}

// The plane f(x, y) = a (x - refX) + b (y - refY) + c through (x[k], y[k], v[k]).
void fitPlane(const double x[3], const double y[3], const double v[3], double refX, double refY,
              float out[3]) {
  const double d1x = x[1] - x[0], d1y = y[1] - y[0];
  const double d2x = x[2] - x[0], d2y = y[2] - y[0];
  const double det = d1x * d2y - d2x * d1y;
  const double dv1 = v[1] - v[0], dv2 = v[2] - v[0];
  const double a = (dv1 * d2y - dv2 * d1y) / det;
  const double b = (dv2 * d1x - dv1 * d2x) / det;
  out[0] = static_cast<float>(a);
  out[1] = static_cast<float>(b);
  out[2] = static_cast<float>(v[0] + a * (refX - x[0]) + b * (refY - y[0]));
}

} // namespace

void setupTriangles(const RasterTriangle* tris, size_t count, std::span<const DrawCall> draws,
                    const Viewport& vp, std::vector<TriangleSetup>& out, SetupCounts& counts) {
  constexpr int64_t kLimit = int64_t(1) << 23; // |sub-pixel coordinate| bound (raster.md)
  const double halfW = 0.5 * vp.width, halfH = 0.5 * vp.height;
  for (size_t i = 0; i < count; ++i) {
    const RasterTriangle& r = tris[i];
    int order[3] = {0, 1, 2};
    int64_t X[3], Y[3];
    double wx[3], wy[3], wz[3], invW[3];
    for (int k = 0; k < 3; ++k) {
      const glm::dvec4 c(r.clip[k]);
      invW[k] = 1.0 / c.w;
      wx[k] = (c.x * invW[k] + 1.0) * halfW;
      wy[k] = (c.y * invW[k] + 1.0) * halfH;
      wz[k] = (c.z * invW[k] + 1.0) * 0.5;
      X[k] = std::clamp(static_cast<int64_t>(std::nearbyint(wx[k] * kSubPixels)), -kLimit, kLimit);
      Y[k] = std::clamp(static_cast<int64_t>(std::nearbyint(wy[k] * kSubPixels)), -kLimit, kLimit);
    }
    const int64_t area2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    if (area2 == 0) {
      ++counts.culled;
      continue;
    }
    if (area2 < 0) { // clockwise in window coordinates: a back face
      if (draws[r.draw].state.cullBackFaces) {
        ++counts.culled;
        continue;
      }
      std::swap(order[1], order[2]); // rasterise it counter-clockwise
    }
    const int64_t minXs = std::min({X[0], X[1], X[2]}), maxXs = std::max({X[0], X[1], X[2]});
    const int64_t minYs = std::min({Y[0], Y[1], Y[2]}), maxYs = std::max({Y[0], Y[1], Y[2]});
    constexpr int64_t kHalf = kSubPixels / 2;
    TriangleSetup s;
    // Pixel i has its centre at sub-pixel (i + 1/2) 2^8: the first and last centres inside.
    s.minX =
        static_cast<int32_t>(std::max<int64_t>(floorDivSub(minXs - kHalf + kSubPixels - 1), 0));
    s.maxX = static_cast<int32_t>(std::min<int64_t>(floorDivSub(maxXs - kHalf), vp.width - 1));
    s.minY =
        static_cast<int32_t>(std::max<int64_t>(floorDivSub(minYs - kHalf + kSubPixels - 1), 0));
    s.maxY = static_cast<int32_t>(std::min<int64_t>(floorDivSub(maxYs - kHalf), vp.height - 1));
    if (s.minX > s.maxX || s.minY > s.maxY)
      continue; // covers no pixel centre
    for (int e = 0; e < 3; ++e) {
      const int a = order[e], b = order[(e + 1) % 3];
      const int64_t dx = X[b] - X[a], dy = Y[b] - Y[a];
      // Inside (left of a -> b): E(x, y) = dx (y - Ya) - dy (x - Xa) >= 0.
      const int64_t A = -dy, B = dx, C = dy * X[a] - dx * Y[a];
      const bool topLeft = dy < 0 || (dy == 0 && dx < 0);
      // At pixel (i, j): E = 2^8 (A i + B j) + c, c = 2^7 (A + B) + C - bias, and
      // E >= 0  <=>  A i + B j + floor(c / 2^8) >= 0.
      const int64_t c = kHalf * (A + B) + C - (topLeft ? 0 : 1);
      s.A[e] = static_cast<int32_t>(A);
      s.B[e] = static_cast<int32_t>(B);
      s.K[e] = floorDivSub(c);
    }
    double px[3], py[3], vz[3], vw[3], vb1[3], vb2[3];
    for (int k = 0; k < 3; ++k) {
      const int o = order[k];
      px[k] = static_cast<double>(X[o]) / kSubPixels; // planes through the snapped vertices
      py[k] = static_cast<double>(Y[o]) / kSubPixels;
      vz[k] = wz[o];
      vw[k] = invW[o];
      vb1[k] = static_cast<double>(r.bary[o].y) * invW[o];
      vb2[k] = static_cast<double>(r.bary[o].z) * invW[o];
    }
    s.refX = static_cast<float>(s.minX);
    s.refY = static_cast<float>(s.minY);
    fitPlane(px, py, vz, s.minX, s.minY, s.depth);
    fitPlane(px, py, vw, s.minX, s.minY, s.invW);
    fitPlane(px, py, vb1, s.minX, s.minY, s.baryOverW[0]);
    fitPlane(px, py, vb2, s.minX, s.minY, s.baryOverW[1]);
    s.draw = r.draw;
    s.triangle = r.triangle;
    out.push_back(s);
  }
}

} // namespace raster::detail
