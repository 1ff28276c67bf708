// rasterise: one triangle inside one tile, hierarchically. Per 8 x 8 block, each edge is
// classified with 64-bit integers at the block's corners: outside (skip the block),
// inside (no test needed) or crossing. Only crossing edges are evaluated per pixel, in
// 32-bit lanes: F = F0 + A dx + B dy with |F0|, |A dx|, |B dy| < 2^28 (raster.md), so
// nothing overflows and coverage is exact. Then the early depth test, and only then
// the attribute work of shade-inl.h. Compiled once per SIMD target (see kernels.cpp).
#if defined(RASTER_RASTERIZE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef RASTER_RASTERIZE_INL_H_
#undef RASTER_RASTERIZE_INL_H_
#else
#define RASTER_RASTERIZE_INL_H_
#endif

#include <algorithm>
#include <bit>
#include <span>

#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include "depth-inl.h"
#include "lanes-inl.h"
#include "shade-inl.h"
#include "stages.h"

HWY_BEFORE_NAMESPACE();
namespace raster::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// A small triangle whose pixels [x0, x1) x [y0, y1) inside the tile are at most N wide
// (and the triangle under 16 pixels a side): lane groups of a window 4, 8 or 16 pixels wide
// and N / 4, N / 8 or N / 16 rows high, laid over the box row group by row group: no block
// classification, one coverage test per group, the covered pixels' stored depths compared one
// by one across blocks, and the passing fragments written one by one. The same integers and the
// same floating-point operations as the block path, lane for lane, so the result is the same bit
// for bit.
template <bool kCommon, class D>
HWY_INLINE uint64_t rasterizeSmall(D d, const TriangleSetup& t, const ShadeInputs& in, int x0,
                                   int x1, int y0, int y1, Framebuffer& fb) {
  const hn::RebindToSigned<D> di;
  const hn::RebindToUnsigned<D> du;
  using V = hn::Vec<D>;
  using VI = hn::Vec<decltype(di)>;
  constexpr size_t kMaxN = HWY_MAX_BYTES / sizeof(float);
  const int N = static_cast<int>(hn::Lanes(d));
  const Modes<kCommon> m{*in.state, in};
  const bool writeDepth = m.writeDepth();
  float* depth = FramebufferAccess::depth(fb);
  uint32_t* color = FramebufferAccess::color(fb);
  uint32_t* prim = FramebufferAccess::prim(fb);

  const int shift = x1 - x0 <= 4 ? 2 : x1 - x0 <= 8 ? 3 : 4; // the window: 4, 8 or 16 pixels wide
  const int rows = N >> shift;
  const VI lane = hn::Iota(di, 0);
  const VI dx = hn::And(lane, hn::Set(di, (1 << shift) - 1));
  const VI dy0 = hn::ShiftRightSame(lane, shift);
  const auto inX = hn::Gt(hn::Set(di, x1 - x0), dx);
  int32_t f0[3];
  for (int e = 0; e < 3; ++e)
    f0[e] = static_cast<int32_t>(int64_t(t.A[e]) * x0 + int64_t(t.B[e]) * y0 + t.K[e]);
  const VI k7 = hn::Set(di, kBlockSize - 1);
  const V half = hn::Set(d, 0.5f);
  uint64_t written = 0;
  for (int gy = 0; gy < y1 - y0; gy += rows) {
    const VI dy = hn::Add(dy0, hn::Set(di, gy));
    auto mask = hn::And(inX, hn::Gt(hn::Set(di, y1 - y0), dy));
    for (int e = 0; e < 3; ++e) {
      const VI f = hn::Add(hn::Add(hn::Set(di, f0[e]), hn::Mul(hn::Set(di, t.A[e]), dx)),
                           hn::Mul(hn::Set(di, t.B[e]), dy));
      mask = hn::And(mask, hn::Gt(f, hn::Set(di, -1))); // F >= 0
    }
    if (hn::AllFalse(di, mask))
      continue;
    // Lanes outside the box address the box's first pixel (read, never written).
    const VI px = hn::IfThenElse(mask, hn::Add(hn::Set(di, x0), dx), hn::Set(di, x0));
    const VI py = hn::IfThenElse(mask, hn::Add(hn::Set(di, y0), dy), hn::Set(di, y0));
    const VI block =
        hn::Add(hn::Mul(hn::ShiftRight<3>(py), hn::Set(di, fb.blocksX())), hn::ShiftRight<3>(px));
    const VI offset = hn::Add(hn::ShiftLeft<6>(block),
                              hn::Add(hn::ShiftLeft<3>(hn::And(py, k7)), hn::And(px, k7)));
    const V x = hn::Add(hn::ConvertTo(d, hn::Sub(px, hn::Set(di, t.minX))), half);
    const V y = hn::Add(hn::ConvertTo(d, hn::Sub(py, hn::Set(di, t.minY))), half);
    const V z = depthAt(d, t.depth, x, y);
    HWY_ALIGN int32_t off[kMaxN];
    HWY_ALIGN float zs[kMaxN];
    HWY_ALIGN uint32_t rgba[kMaxN];
    hn::Store(offset, di, off);
    hn::Store(z, d, zs);
    uint64_t bits = maskBits(di, mask);
    if (m.depthTest()) {
      // The covered pixels' stored depths one by one: a few per triangle, fewer loads than a
      // gather of every lane. The same comparison as depthPasses, lane for lane.
      uint64_t pass = 0;
      for (uint64_t b = bits; b; b &= b - 1) {
        const int i = std::countr_zero(b);
        pass |= uint64_t(depthPassesOne(m.depthFunc(), zs[i], depth[off[i]])) << i;
      }
      if (pass == 0)
        continue;
      bits = pass;
    }
    if (m.colorWrite()) {
      auto rgbaV = shadePixels<kCommon>(d, t, in, x, y);
      if (m.blend() != Blend::None) // lanes outside the box read the box's first pixel
        rgbaV = blendPixels(d, m.blend(), rgbaV, hn::GatherIndex(du, color, offset));
      hn::Store(rgbaV, du, rgba);
    }
    written += static_cast<uint64_t>(std::popcount(bits));
    for (; bits; bits &= bits - 1) {
      const int i = std::countr_zero(bits);
      if (writeDepth)
        depth[off[i]] = zs[i];
      if (m.blend() == Blend::None)
        prim[off[i]] = in.primitiveId;
      if (m.colorWrite())
        color[off[i]] = rgba[i];
    }
  }
  return written;
}

template <bool kCommon>
HWY_INLINE uint64_t rasterizeTriangle(const TriangleSetup& t, const ShadeInputs& in,
                                      const TileRect& rect, Framebuffer& fb) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const hn::RebindToUnsigned<decltype(d)> du;
  using V = hn::Vec<decltype(d)>;
  using VI = hn::Vec<decltype(di)>;
  const int N = static_cast<int>(hn::Lanes(d));

  const int x0 = std::max(int(t.minX), rect.x0), x1 = std::min(t.maxX + 1, rect.x1);
  const int y0 = std::max(int(t.minY), rect.y0), y1 = std::min(t.maxY + 1, rect.y1);
  if (x0 >= x1 || y0 >= y1)
    return 0;
  if (N >= 4 && x1 - x0 <= N && t.smallEdges)
    return rasterizeSmall<kCommon>(d, t, in, x0, x1, y0, y1, fb);
  const Modes<kCommon> m{*in.state, in};
  const bool writeDepth = m.writeDepth();
  const VI prim = hn::Set(di, static_cast<int32_t>(in.primitiveId));
  const VI iota = hn::Iota(di, 0);
  // A flat colour is the same in every lane group: packed once for the triangle, not per group.
  const bool flat = m.shading() == Shading::Flat;
  const auto flatColor =
      flat ? shadePixels<kCommon>(d, t, in, hn::Zero(d), hn::Zero(d)) : hn::Zero(du);
  auto shade = [&](V x, V y) { return flat ? flatColor : shadePixels<kCommon>(d, t, in, x, y); };
  uint64_t written = 0;

  for (int by = y0 & ~(kBlockSize - 1); by < y1; by += kBlockSize)
    for (int bx = x0 & ~(kBlockSize - 1); bx < x1; bx += kBlockSize) {
      // Classify the edges at the block's pixel centres (dx, dy in 0..7).
      int32_t F0[3], A[3], B[3];
      int crossing = 0;
      bool outside = false;
      for (int e = 0; e < 3 && !outside; ++e) {
        const int64_t f = int64_t(t.A[e]) * bx + int64_t(t.B[e]) * by + t.K[e];
        const int64_t a7 = 7 * int64_t(t.A[e]), b7 = 7 * int64_t(t.B[e]);
        const int64_t fmax = f + std::max<int64_t>(a7, 0) + std::max<int64_t>(b7, 0);
        const int64_t fmin = f + std::min<int64_t>(a7, 0) + std::min<int64_t>(b7, 0);
        if (fmax < 0)
          outside = true;
        else if (fmin < 0) {
          F0[crossing] = static_cast<int32_t>(f);
          A[crossing] = t.A[e];
          B[crossing] = t.B[e];
          ++crossing;
        }
      }
      if (outside)
        continue;
      // The part of the block inside the bounding box and the tile.
      const int lx0 = std::max(x0 - bx, 0), lx1 = std::min(x1 - bx, kBlockSize);
      const int ly0 = std::max(y0 - by, 0), ly1 = std::min(y1 - by, kBlockSize);
      const bool wholeBlock = lx0 == 0 && ly0 == 0 && lx1 == kBlockSize && ly1 == kBlockSize;
      const size_t offset = fb.blockOffset(bx / kBlockSize, by / kBlockSize);
      float* depth = FramebufferAccess::depth(fb) + offset;
      uint32_t* color = FramebufferAccess::color(fb) + offset;
      uint32_t* primOut = FramebufferAccess::prim(fb) + offset;
      // Pixel centres relative to the triangle's reference point, exactly.
      const int rx = bx - t.minX, ry = by - t.minY;

      // Only the lane groups that hold rows of the bounding box (small triangles cover a
      // few rows of their block); the rows outside would have an empty mask anyway.
      const int pFirst = ly0 * kBlockSize / N * N, pEnd = ly1 * kBlockSize;
      for (int p = pFirst; p < pEnd; p += N) {
        const VI lane = hn::Add(iota, hn::Set(di, p));
        const VI dx = hn::And(lane, hn::Set(di, kBlockSize - 1));
        const VI dy = hn::ShiftRight<3>(lane);
        auto mask = hn::FirstN(di, static_cast<size_t>(N));
        if (!wholeBlock)
          mask = hn::And(hn::And(hn::Gt(dx, hn::Set(di, lx0 - 1)), hn::Gt(hn::Set(di, lx1), dx)),
                         hn::And(hn::Gt(dy, hn::Set(di, ly0 - 1)), hn::Gt(hn::Set(di, ly1), dy)));
        for (int e = 0; e < crossing; ++e) {
          const VI f = hn::Add(hn::Add(hn::Set(di, F0[e]), hn::Mul(hn::Set(di, A[e]), dx)),
                               hn::Mul(hn::Set(di, B[e]), dy));
          mask = hn::And(mask, hn::Gt(f, hn::Set(di, -1))); // F >= 0
        }
        if (hn::AllFalse(di, mask))
          continue;
        const V half = hn::Set(d, 0.5f);
        const V x = hn::Add(hn::ConvertTo(d, hn::Add(dx, hn::Set(di, rx))), half);
        const V y = hn::Add(hn::ConvertTo(d, hn::Add(dy, hn::Set(di, ry))), half);
        auto fmask = hn::RebindMask(d, mask);
        const V z = depthAt(d, t.depth, x, y);
        if (m.depthTest()) { // early depth test, before any attribute work
          const V stored = hn::LoadU(d, depth + p);
          fmask = hn::And(fmask, depthPasses(d, m.depthFunc(), z, stored));
          if (hn::AllFalse(d, fmask))
            continue;
          if (writeDepth)
            hn::BlendedStore(z, fmask, d, depth + p);
        }
        const auto umask = hn::RebindMask(du, fmask);
        if (m.blend() == Blend::None) {
          hn::BlendedStore(hn::BitCast(du, prim), umask, du, primOut + p);
          if (m.colorWrite())
            hn::BlendedStore(shade(x, y), umask, du, color + p);
        } else if (m.colorWrite()) {
          const auto blended = blendPixels(d, m.blend(), shade(x, y), hn::LoadU(du, color + p));
          hn::BlendedStore(blended, umask, du, color + p);
        }
        written += hn::CountTrue(d, fmask);
      }
    }
  return written;
}

// The set-up records ahead in the bin whose cache lines are asked for early: the record
// (kRecordsAhead, stages.h; the tile loop asks for those past the bin's end), and the normals of
// its vertices (whose indices the record holds, read from one prefetched before). A frame of a
// million triangles drew 5 % faster for the normals' prefetch and the indices' it then needed (the
// headline's vertices stay in cache; docs/benchmarks.md).
inline constexpr size_t kNormalsAhead = 2;
inline constexpr size_t kCacheLine = 64;

template <bool kCommon>
HWY_INLINE uint64_t rasterizeBinT(const TriangleSetup* setups, std::span<const uint32_t> bin,
                                  const DrawCall& draw, ShadeInputs& in, const TileRect& rect,
                                  Framebuffer& fb) {
  static_assert(sizeof(TriangleSetup) % kCacheLine == 0 && alignof(TriangleSetup) == kCacheLine);
  const Modes<kCommon> m{draw.state, in};
  const glm::vec3* normals = draw.normals.data();
  uint64_t written = 0;
  for (size_t j = 0; j < bin.size(); ++j) {
    if (j + kRecordsAhead < bin.size()) {
      const char* ahead = reinterpret_cast<const char*>(&setups[bin[j + kRecordsAhead]]);
      for (size_t b = 0; b < sizeof(TriangleSetup); b += kCacheLine)
        hwy::Prefetch(ahead + b);
    }
    if (m.hasNormals() && j + kNormalsAhead < bin.size()) {
      const uint32_t* ahead = setups[bin[j + kNormalsAhead]].idx;
      for (int k = 0; k < 3; ++k)
        hwy::Prefetch(&normals[ahead[k]]);
    }
    const TriangleSetup& t = setups[bin[j]];
    in.idx = t.idx;
    in.primitiveId = draw.primitiveBase + t.triangle;
    written += rasterizeTriangle<kCommon>(t, in, rect, fb);
  }
  return written;
}

inline uint64_t rasterizeBinImpl(const TriangleSetup* setups, std::span<const uint32_t> bin,
                                 const DrawCall& draw, ShadeInputs in, const TileRect& rect,
                                 Framebuffer& fb) {
  if (isCommonState(draw.state, in))
    return rasterizeBinT<true>(setups, bin, draw, in, rect, fb);
  return rasterizeBinT<false>(setups, bin, draw, in, rect, fb);
}

} // namespace raster::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif
