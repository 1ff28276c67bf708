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

// Fits planes f(x, y) = a (x - refX) + b (y - refY) + c through three points.
struct PlaneFitter {
  double x0, y0, d1x, d1y, d2x, d2y, invDet, refX, refY;
  PlaneFitter(const double x[3], const double y[3], double rx, double ry)
      : x0(x[0]), y0(y[0]), d1x(x[1] - x[0]), d1y(y[1] - y[0]), d2x(x[2] - x[0]), d2y(y[2] - y[0]),
        invDet(1.0 / (d1x * d2y - d2x * d1y)), refX(rx), refY(ry) {}
  void fit(const double v[3], float out[3]) const {
    const double dv1 = v[1] - v[0], dv2 = v[2] - v[0];
    const double a = (dv1 * d2y - dv2 * d1y) * invDet;
    const double b = (dv2 * d1x - dv1 * d2x) * invDet;
    out[0] = static_cast<float>(a);
    out[1] = static_cast<float>(b);
    out[2] = static_cast<float>(v[0] + a * (refX - x0) + b * (refY - y0));
  }
};

// Sets up one triangle; false when it is culled (counted) or covers no pixel centre (its box
// holds none, or it holds at most kFewCentres and the triangle none of them).
// xy: the snapped positions; zw(k) gives vertex k's window depth and 1/w, read only
// for triangles that survive culling.
template <class DepthAndW>
bool setupOne(const glm::i32vec2 xy[3], DepthAndW zw, const glm::vec3 bary[3], bool cullBackFaces,
              const Viewport& vp, TriangleSetup& s, SetupCounts& counts) {
  int order[3] = {0, 1, 2};
  const int64_t X[3] = {xy[0].x, xy[1].x, xy[2].x}, Y[3] = {xy[0].y, xy[1].y, xy[2].y};
  const int64_t area2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
  if (area2 == 0) {
    ++counts.culled;
    return false;
  }
  if (area2 < 0) { // clockwise in window coordinates: a back face
    if (cullBackFaces) {
      ++counts.culled;
      return false;
    }
    std::swap(order[1], order[2]); // rasterise it counter-clockwise
  }
  const int64_t minXs = std::min({X[0], X[1], X[2]}), maxXs = std::max({X[0], X[1], X[2]});
  const int64_t minYs = std::min({Y[0], Y[1], Y[2]}), maxYs = std::max({Y[0], Y[1], Y[2]});
  constexpr int64_t kHalf = kSubPixels / 2;
  // Pixel i has its centre at sub-pixel (i + 1/2) 2^8: the first and last centres inside,
  // clamped to the target (an empty range stays empty; int16 holds every clamped value).
  auto firstCentre = [](int64_t lo, int size) {
    return static_cast<int16_t>(
        std::clamp<int64_t>(floorDivSub(lo - kHalf + kSubPixels - 1), 0, size));
  };
  auto lastCentre = [](int64_t hi, int size) {
    return static_cast<int16_t>(std::clamp<int64_t>(floorDivSub(hi - kHalf), -1, size - 1));
  };
  s.minX = firstCentre(minXs, vp.width);
  s.maxX = lastCentre(maxXs, vp.width);
  s.minY = firstCentre(minYs, vp.height);
  s.maxY = lastCentre(maxYs, vp.height);
  if (s.minX > s.maxX || s.minY > s.maxY)
    return false; // covers no pixel centre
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
  s.smallEdges = 1;
  for (int e = 0; e < 3; ++e)
    if (std::abs(s.A[e]) >= kSmallEdge || std::abs(s.B[e]) >= kSmallEdge)
      s.smallEdges = 0;
  // A box of at most kFewCentres pixel centres (a triangle of a pixel or two) may hold none of
  // them inside the triangle (a sliver between centres): dropped here, as an empty box is.
  const int boxW = s.maxX - s.minX + 1, boxH = s.maxY - s.minY + 1;
  if (boxW * boxH <= kFewCentres) {
    bool covers = false;
    for (int k = 0; k < boxW * boxH && !covers; ++k) {
      const int64_t i = s.minX + k % boxW, j = s.minY + k / boxW;
      covers = true;
      for (int e = 0; e < 3; ++e)
        covers &= int64_t(s.A[e]) * i + int64_t(s.B[e]) * j + s.K[e] >= 0;
    }
    if (!covers)
      return false;
  }
  double px[3], py[3], vz[3], vw[3], vb1[3], vb2[3];
  for (int k = 0; k < 3; ++k) {
    const int o = order[k];
    const glm::dvec2 w = zw(o);
    px[k] = static_cast<double>(X[o]) / kSubPixels; // planes through the snapped vertices
    py[k] = static_cast<double>(Y[o]) / kSubPixels;
    vz[k] = w.x;
    vw[k] = w.y;
    vb1[k] = static_cast<double>(bary[o].y) * w.y;
    vb2[k] = static_cast<double>(bary[o].z) * w.y;
  }
  const PlaneFitter planes(px, py, s.minX, s.minY);
  planes.fit(vz, s.depth);
  planes.fit(vw, s.invW);
  planes.fit(vb1, s.baryOverW[0]);
  planes.fit(vb2, s.baryOverW[1]);
  return true;
}

} // namespace

bool setupClipped(const ClippedTriangle& c, bool cullBackFaces, const Viewport& vp,
                  TriangleSetup& s, SetupCounts& counts) {
  const glm::i32vec2 xy[3] = {c.v[0].XY, c.v[1].XY, c.v[2].XY};
  return setupOne(
      xy, [&](int k) { return glm::dvec2(c.v[k].z, c.v[k].invW); }, c.bary, cullBackFaces, vp, s,
      counts);
}

uint32_t setupTriangles(const ClipOutput& in, const DrawCall& draw, const TransformedVertices& v,
                        const Viewport& vp, const TileGrid& grid, std::vector<TriangleSetup>& out,
                        ChunkBins& bins, SetupCounts& counts) {
  const bool cull = draw.state.cullBackFaces;
  if (out.size() < in.refs.size())
    out.resize(in.refs.size());
  TriangleSetup s;
  uint32_t n = 0;
  for (const TriangleRef& r : in.refs) {
    bool kept;
    if (r.clipped == kUnclipped) {
      const uint32_t* idx = &draw.indices[3 * size_t(r.triangle)];
      const ProjectedVertex* p[3] = {&v.projected[idx[0]], &v.projected[idx[1]],
                                     &v.projected[idx[2]]};
      const glm::i32vec2 xy[3] = {p[0]->XY, p[1]->XY, p[2]->XY};
      kept = setupOne(
          xy, [&](int k) { return glm::dvec2(p[k]->z, p[k]->invW); }, kCornerBary, cull, vp, s,
          counts);
    } else {
      kept = setupClipped(in.clipped[r.clipped], cull, vp, s, counts);
    }
    if (!kept)
      continue;
    setTriangle(s, draw, r.triangle);
    binTriangle(s, n, grid, bins);
    storeStreaming(s, out[n]);
    ++n;
  }
  streamingDone();
  return n;
}

} // namespace raster::detail
