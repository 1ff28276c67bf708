// setup in lanes: one submitted triangle per double lane. Compiled once per SIMD target (see
// kernels.cpp). The clipper's unclipped triangles are set up N at a time: facing, culling and
// the bounding box first, from the snapped positions alone; then, only when a lane survives,
// the edge functions and the four plane fits. Every integer of setup.cpp's setupOne (edge
// coefficients, the area, the top-left bias) is below 2^53 in magnitude, so it is exact in a
// double lane, and the plane fits are the same IEEE double operations in the same order with
// no fused multiply-add: the records equal setupTriangles' (setup.cpp) bit for bit, on every
// target. Triangles the clipper made go through setupOne itself, in their place, so the
// records and the bins keep submission order.
#if defined(RASTER_SETUP_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef RASTER_SETUP_INL_H_
#undef RASTER_SETUP_INL_H_
#else
#define RASTER_SETUP_INL_H_
#endif

#include <bit>

#include <hwy/highway.h>

#include "stages.h"

HWY_BEFORE_NAMESPACE();
namespace raster::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

inline void setupTrianglesImpl(const ClipOutput& in, const DrawCall& draw,
                               const TransformedVertices& v, const Viewport& vp,
                               const TileGrid& grid, std::vector<TriangleSetup>& out,
                               ChunkBins& bins, SetupCounts& counts) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<int32_t, decltype(dd)> di;
  const hn::Rebind<float, decltype(dd)> df;
  const hn::RebindToSigned<decltype(dd)> dl; // int64
  using VD = hn::Vec<decltype(dd)>;
  using MD = hn::Mask<decltype(dd)>;
  constexpr size_t kMaxN = HWY_MAX_BYTES / sizeof(double);
  const size_t N = hn::Lanes(dd);
  const bool cull = draw.state.cullBackFaces;
  const size_t nRefs = in.refs.size();
  if (out.size() < nRefs)
    out.resize(nRefs);

  // Lane inputs: the snapped positions, window depth and 1 / w of each corner.
  HWY_ALIGN double X[3][kMaxN] = {}, Y[3][kMaxN] = {}, Z[3][kMaxN] = {}, W[3][kMaxN] = {};
  // Lane results, read back one kept lane at a time.
  HWY_ALIGN int32_t edgeA[3][kMaxN], edgeB[3][kMaxN], box[4][kMaxN];
  HWY_ALIGN int64_t edgeK[3][kMaxN];
  HWY_ALIGN float plane[4][3][kMaxN]; // depth, 1 / w, b1 / w, b2 / w: p[0], p[1], p[2]

  const VD zero = hn::Zero(dd), one = hn::Set(dd, 1.0);
  const VD toPixels = hn::Set(dd, 1.0 / kSubPixels); // exact: a power of two
  const VD half = hn::Set(dd, kSubPixels / 2);
  auto bitsOf = [&](MD m) {
    uint8_t bytes[(kMaxN + 7) / 8] = {};
    hn::StoreMaskBits(dd, m, bytes);
    uint64_t bits = 0;
    for (size_t b = 0; b < (N + 7) / 8; ++b)
      bits |= uint64_t(bytes[b]) << (8 * b);
    return bits;
  };

  TriangleSetup s;
  uint32_t n = 0;
  for (size_t g = 0; g < nRefs; g += N) {
    const size_t count = std::min(N, nRefs - g);
    uint64_t unclipped = 0;
    for (size_t l = 0; l < count; ++l) {
      const TriangleRef& r = in.refs[g + l];
      if (r.clipped != kUnclipped)
        continue;
      unclipped |= uint64_t(1) << l;
      const uint32_t* idx = &draw.indices[3 * size_t(r.triangle)];
      for (int k = 0; k < 3; ++k) {
        const glm::i32vec2 xy = v.windowXY[idx[k]];
        X[k][l] = xy.x;
        Y[k][l] = xy.y;
      }
    }
    uint64_t kept = 0;
    if (unclipped) {
      const VD x0 = hn::Load(dd, X[0]), y0 = hn::Load(dd, Y[0]);
      VD x1 = hn::Load(dd, X[1]), y1 = hn::Load(dd, Y[1]);
      VD x2 = hn::Load(dd, X[2]), y2 = hn::Load(dd, Y[2]);
      const VD area2 = hn::Sub(hn::Mul(hn::Sub(x1, x0), hn::Sub(y2, y0)),
                               hn::Mul(hn::Sub(x2, x0), hn::Sub(y1, y0)));
      const MD back = hn::Lt(area2, zero); // clockwise: rasterised counter-clockwise
      MD culled = hn::Eq(area2, zero);
      if (cull)
        culled = hn::Or(culled, back);
      const uint64_t culledBits = bitsOf(culled) & unclipped;
      counts.culled += static_cast<uint64_t>(std::popcount(culledBits));
      // The first and last pixel centres inside the box, clamped to the target.
      const VD minXs = hn::Min(hn::Min(x0, x1), x2), maxXs = hn::Max(hn::Max(x0, x1), x2);
      const VD minYs = hn::Min(hn::Min(y0, y1), y2), maxYs = hn::Max(hn::Max(y0, y1), y2);
      auto firstCentre = [&](VD lo, int size) {
        const VD c = hn::Floor(hn::Mul(hn::Add(lo, hn::Set(dd, kSubPixels / 2 - 1)), toPixels));
        return hn::Min(hn::Max(c, zero), hn::Set(dd, size));
      };
      auto lastCentre = [&](VD hi, int size) {
        const VD c = hn::Floor(hn::Mul(hn::Sub(hi, half), toPixels));
        return hn::Min(hn::Max(c, hn::Set(dd, -1.0)), hn::Set(dd, size - 1));
      };
      const VD minX = firstCentre(minXs, vp.width), maxX = lastCentre(maxXs, vp.width);
      const VD minY = firstCentre(minYs, vp.height), maxY = lastCentre(maxYs, vp.height);
      const MD empty = hn::Or(hn::Gt(minX, maxX), hn::Gt(minY, maxY));
      kept = unclipped & ~culledBits & ~bitsOf(empty);
      if (kept) {
        for (uint64_t b = kept; b; b &= b - 1) {
          const size_t l = static_cast<size_t>(std::countr_zero(b));
          const uint32_t* idx = &draw.indices[3 * size_t(in.refs[g + l].triangle)];
          for (int k = 0; k < 3; ++k) {
            const glm::dvec2 zw = v.windowZW[idx[k]];
            Z[k][l] = zw.x;
            W[k][l] = zw.y;
          }
        }
        hn::Store(hn::DemoteTo(di, minX), di, box[0]);
        hn::Store(hn::DemoteTo(di, minY), di, box[1]);
        hn::Store(hn::DemoteTo(di, maxX), di, box[2]);
        hn::Store(hn::DemoteTo(di, maxY), di, box[3]);
        const VD z0 = hn::Load(dd, Z[0]), w0 = hn::Load(dd, W[0]);
        VD z1 = hn::Load(dd, Z[1]), w1 = hn::Load(dd, W[1]);
        VD z2 = hn::Load(dd, Z[2]), w2 = hn::Load(dd, W[2]);
        // b1 / w and b2 / w of the corners: corner 1 has b1 = 1, corner 2 has b2 = 1.
        const VD zw0 = hn::Mul(zero, w0);
        VD b11 = w1, b12 = hn::Mul(zero, w2), b21 = hn::Mul(zero, w1), b22 = w2;
        // A back face drawn: corners 1 and 2 swap places.
        auto swap = [&](VD& a, VD& b) {
          const VD t = hn::IfThenElse(back, b, a);
          b = hn::IfThenElse(back, a, b);
          a = t;
        };
        swap(x1, x2);
        swap(y1, y2);
        swap(z1, z2);
        swap(w1, w2);
        // (b11, b12): b1 / w at corners 1 and 2 after the swap; likewise b2.
        {
          const VD t = hn::IfThenElse(back, b12, b11);
          b12 = hn::IfThenElse(back, b11, b12);
          b11 = t;
          const VD u = hn::IfThenElse(back, b22, b21);
          b22 = hn::IfThenElse(back, b21, b22);
          b21 = u;
        }
        // Edge e from corner e to corner e + 1: E = dx (y - Ya) - dy (x - Xa) >= 0 inside.
        const VD xs[3] = {x0, x1, x2}, ys[3] = {y0, y1, y2};
        for (int e = 0; e < 3; ++e) {
          const VD xa = xs[e], ya = ys[e], xb = xs[(e + 1) % 3], yb = ys[(e + 1) % 3];
          const VD dx = hn::Sub(xb, xa), dy = hn::Sub(yb, ya);
          const VD a = hn::Neg(dy), b = dx;
          const VD c = hn::Sub(hn::Mul(dy, xa), hn::Mul(dx, ya));
          const MD topLeft = hn::Or(hn::Lt(dy, zero), hn::And(hn::Eq(dy, zero), hn::Lt(dx, zero)));
          const VD k =
              hn::Sub(hn::Add(hn::Mul(half, hn::Add(a, b)), c), hn::IfThenZeroElse(topLeft, one));
          hn::Store(hn::DemoteTo(di, a), di, edgeA[e]);
          hn::Store(hn::DemoteTo(di, b), di, edgeB[e]);
          hn::Store(hn::ConvertTo(dl, hn::Floor(hn::Mul(k, toPixels))), dl, edgeK[e]);
        }
        // The planes through the snapped corners, relative to the box's first centre.
        const VD px0 = hn::Mul(x0, toPixels), py0 = hn::Mul(y0, toPixels);
        const VD d1x = hn::Sub(hn::Mul(x1, toPixels), px0),
                 d1y = hn::Sub(hn::Mul(y1, toPixels), py0);
        const VD d2x = hn::Sub(hn::Mul(x2, toPixels), px0),
                 d2y = hn::Sub(hn::Mul(y2, toPixels), py0);
        const VD invDet = hn::Div(one, hn::Sub(hn::Mul(d1x, d2y), hn::Mul(d2x, d1y)));
        const VD rx = hn::Sub(minX, px0), ry = hn::Sub(minY, py0);
        auto fit = [&](VD v0, VD v1, VD v2, float(*p)[kMaxN]) {
          const VD dv1 = hn::Sub(v1, v0), dv2 = hn::Sub(v2, v0);
          const VD a = hn::Mul(hn::Sub(hn::Mul(dv1, d2y), hn::Mul(dv2, d1y)), invDet);
          const VD b = hn::Mul(hn::Sub(hn::Mul(dv2, d1x), hn::Mul(dv1, d2x)), invDet);
          hn::Store(hn::DemoteTo(df, a), df, p[0]);
          hn::Store(hn::DemoteTo(df, b), df, p[1]);
          hn::Store(hn::DemoteTo(df, hn::Add(hn::Add(v0, hn::Mul(a, rx)), hn::Mul(b, ry))), df,
                    p[2]);
        };
        fit(z0, z1, z2, plane[0]);
        fit(w0, w1, w2, plane[1]);
        fit(zw0, b11, b12, plane[2]);
        fit(zw0, b21, b22, plane[3]);
      }
    }
    // The records in submission order: the kept lanes, and the clipper's triangles in place.
    if (kept == 0 && unclipped == (uint64_t(1) << count) - 1)
      continue;
    for (size_t l = 0; l < count; ++l) {
      const TriangleRef& r = in.refs[g + l];
      if (r.clipped != kUnclipped) {
        if (!setupClipped(in.clipped[r.clipped], cull, vp, s, counts))
          continue;
      } else if (kept >> l & 1) {
        for (int e = 0; e < 3; ++e) {
          s.A[e] = edgeA[e][l];
          s.B[e] = edgeB[e][l];
          s.K[e] = edgeK[e][l];
        }
        s.minX = static_cast<int16_t>(box[0][l]);
        s.minY = static_cast<int16_t>(box[1][l]);
        s.maxX = static_cast<int16_t>(box[2][l]);
        s.maxY = static_cast<int16_t>(box[3][l]);
        for (int k = 0; k < 3; ++k) {
          s.depth[k] = plane[0][k][l];
          s.invW[k] = plane[1][k][l];
          s.baryOverW[0][k] = plane[2][k][l];
          s.baryOverW[1][k] = plane[3][k][l];
        }
      } else {
        continue;
      }
      s.triangle = r.triangle;
      binTriangle(s, n, grid, bins);
      storeStreaming(s, out[n]);
      ++n;
    }
  }
  streamingDone();
}

} // namespace raster::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif
