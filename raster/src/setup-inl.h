// clip and setup fused, in lanes: one submitted triangle per double lane. Compiled once per
// SIMD target (see kernels.cpp). N triangles at a time: their indices checked and their
// outcodes read (trivial accept and reject, as clip.cpp), then facing, culling and the
// bounding box from the snapped positions alone, then, only when a lane survives, the edge
// functions and the four plane fits. Every integer of setup.cpp's setupOne (edge coefficients,
// the area, the top-left bias) is below 2^53 in magnitude, so it is exact in a double lane, and
// the plane fits are the same IEEE double operations in the same order with no fused
// multiply-add: the records equal those of clipTriangles then setupTriangles (clip.cpp,
// setup.cpp) bit for bit, on every target. A triangle that one user plane alone cuts is clipped in
// lanes too, its one or two fans set up as the submitted triangles are; any other that needs
// clipping goes through clipTriangle and setupClipped. Either way its records come in its place,
// so the records and the bins keep submission order.
#if defined(RASTER_SETUP_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef RASTER_SETUP_INL_H_
#undef RASTER_SETUP_INL_H_
#else
#define RASTER_SETUP_INL_H_
#endif

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstring>

#include <hwy/highway.h>

#include "lanes-inl.h"
#include "stages.h"
#include "vertex-inl.h"

HWY_BEFORE_NAMESPACE();
namespace raster::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Vertex indices in lanes are 32-bit (signed: promoted to 64 bits, they address the depth and
// 1 / w of the projected vertices, as doubles, at 3 v and 3 v + 1); a draw with more vertices goes
// through the plain stages.
inline constexpr size_t kMaxLaneVertices = size_t(1) << 30;

// Streams the record whose 16-byte chunk c is at chunks + c * chunkStride + 16 l (as
// storeStreamingChunks). On AVX-512, as two 64-byte non-temporal stores, each a whole cache line of
// the record (aligned to its 128 bytes), rather than eight of 16 bytes.
HWY_INLINE void streamRecord(const unsigned char* chunks, size_t chunkStride, size_t l,
                             TriangleSetup& dst) {
#if HWY_TARGET == HWY_AVX3
  static_assert(kRecordChunks == 8 && alignof(TriangleSetup) == 64);
  auto chunk = [&](size_t c) {
    return _mm_load_si128(reinterpret_cast<const __m128i*>(chunks + c * chunkStride + 16 * l));
  };
  __m512i* to = reinterpret_cast<__m512i*>(&dst);
  for (size_t half = 0; half < 2; ++half) {
    const size_t c = 4 * half;
    __m512i v = _mm512_castsi128_si512(chunk(c));
    v = _mm512_inserti32x4(v, chunk(c + 1), 1);
    v = _mm512_inserti32x4(v, chunk(c + 2), 2);
    v = _mm512_inserti32x4(v, chunk(c + 3), 3);
    _mm512_stream_si512(to + half, v);
  }
#else
  storeStreamingChunks(chunks, chunkStride, l, dst);
#endif
}

// The lane bodies below are lambdas, inlined where they are called: not inlined, the lanes'
// setup passed its vectors through memory, and the paper's scene drew 2 % slower on one thread.
#ifndef RASTER_INLINE_LAMBDA
#define RASTER_INLINE_LAMBDA __attribute__((always_inline))
#endif

inline uint32_t clipSetupTrianglesImpl(const DrawCall& draw, const TransformedVertices& v,
                                       const Viewport& vp, uint32_t first, uint32_t last,
                                       const TileGrid& grid, ClipOutput& clipped,
                                       std::vector<TriangleSetup>& out, ChunkBins& bins,
                                       ClipSetupCounts& counts) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<int32_t, decltype(dd)> di;
  const hn::Rebind<uint32_t, decltype(dd)> du;
  const hn::Rebind<float, decltype(dd)> df;
  const hn::RebindToSigned<decltype(dd)> dl; // int64
  using VD = hn::Vec<decltype(dd)>;
  using VI = hn::Vec<decltype(di)>;
  using VU = hn::Vec<decltype(du)>;
  using VL = hn::Vec<decltype(dl)>;
  using MD = hn::Mask<decltype(dd)>;
  constexpr size_t kMaxN = HWY_MAX_BYTES / sizeof(double);
  const size_t N = hn::Lanes(dd);
  const bool cull = draw.state.cullBackFaces;
  const size_t nVertices = draw.positions.size();
  if (nVertices > kMaxLaneVertices) { // the plain stages: lanes index in 32 bits
    ClipOutput all;
    all.draw = clipped.draw;
    clipTriangles(draw, v, vp, first, last, all);
    counts.afterClip += all.refs.size();
    clipped.needClipping += all.needClipping;
    return setupTriangles(all, draw, v, vp, grid, out, bins, counts.setup);
  }
  // One record per submitted triangle at most, but for the clipper's fans (grown below).
  if (out.size() < last - first)
    out.resize(last - first);

  // A group's lane results, read back one kept lane at a time (written for every group with a kept
  // lane before it is read; zeroed once so that no compiler need prove it). The records themselves
  // are laid out by interleaving stores, already in their place in memory: 16 bytes c of lane l's
  // record are chunks[c][16 l ...], so that each kept lane's record is streamed out with eight
  // 16-byte loads and no field copied on its own. The edges and the box are also kept by field,
  // for binning. One set for the submitted triangles, and one for each of the two fans of the
  // triangles that one user plane alone cuts (below).
  static_assert(
      sizeof(TriangleSetup) == kRecordChunks * 16 && offsetof(TriangleSetup, B) == 12 &&
          offsetof(TriangleSetup, K) == 24 && offsetof(TriangleSetup, minX) == 48 &&
          offsetof(TriangleSetup, depth) == 56 && offsetof(TriangleSetup, invW) == 68 &&
          offsetof(TriangleSetup, baryOverW) == 80 && offsetof(TriangleSetup, triangle) == 104 &&
          offsetof(TriangleSetup, smallEdges) == 108 && offsetof(TriangleSetup, idx) == 112,
      "the record's chunks below");
  struct LaneRecords {
    alignas(64) unsigned char chunks[kRecordChunks][16 * kMaxN];
    HWY_ALIGN int32_t edgeA[3][kMaxN], edgeB[3][kMaxN], box[4][kMaxN];
    HWY_ALIGN int64_t edgeK[3][kMaxN];
  };
  LaneRecords lanes{}, fanA{}, fanB{};
  HWY_ALIGN uint32_t tri[3 * kMaxN] = {}; // the last, partial group's indices, padded with 0

  const VD zero = hn::Zero(dd), one = hn::Set(dd, 1.0);
  const VD toPixels = hn::Set(dd, 1.0 / kSubPixels); // exact: a power of two
  const VD half = hn::Set(dd, kSubPixels / 2);
  const VU notFinite = hn::Set(du, kNotFinite);
  const double* zwBase = &v.projected[0].z; // vertex i's z at 3 i, its 1 / w at 3 i + 1
  // A record the clipper's triangles are set up in; appended (of submitted triangle t) and binned
  // by emit.
  TriangleSetup s;
  uint32_t n = 0;
  auto grow = [&] {
    if (n == out.size())
      out.resize(out.size() + out.size() / 2 + 16);
  };
  auto emit = [&](uint32_t t) {
    grow();
    setTriangle(s, draw, t);
    binTriangle(s, n, grid, bins);
    storeStreaming(s, out[n]);
    ++n;
  };
  // Lane l's record, from its chunks; binned from its box (and its edges, for a box over several
  // tiles) as binTriangle bins it.
  auto emitLane = [&](const LaneRecords& r, size_t l) {
    grow();
    binBox(r.box[0][l], r.box[1][l], r.box[2][l], r.box[3][l], n, grid, bins,
           [&](int tx0, int tx1, int ty0, int ty1) {
             TriangleSetup edges;
             for (int e = 0; e < 3; ++e) {
               edges.A[e] = r.edgeA[e][l];
               edges.B[e] = r.edgeB[e][l];
               edges.K[e] = r.edgeK[e][l];
             }
             edges.minX = static_cast<int16_t>(r.box[0][l]);
             edges.minY = static_cast<int16_t>(r.box[1][l]);
             edges.maxX = static_cast<int16_t>(r.box[2][l]);
             edges.maxY = static_cast<int16_t>(r.box[3][l]);
             binTriangleSpanning(edges, n, grid, tx0, tx1, ty0, ty1, bins);
           });
    streamRecord(&r.chunks[0][0], sizeof(r.chunks[0]), l, out[n]);
    ++n;
  };

  // setup.cpp's setupOne for the lanes `candidates` of N triangles at once, into rec: corner k at
  // (x[k], y[k]) in sub-pixels (snapped integers, as doubles). zwb(z, w, b1, b2) gives each
  // corner's window depth, 1 / w, b1 / w and b2 / w (b the corner's barycentric coordinates in the
  // submitted triangle), asked for only when a lane survives culling and the box. The records name
  // the submitted triangles `triangles` and their vertices vi[k]. Counts the lanes culled; returns
  // those kept.
  auto setupLanes = [&](uint64_t candidates, const VD(&x)[3], const VD(&y)[3], auto&& zwb,
                        VI triangles, const VI(&vi)[3], LaneRecords& rec)
                        RASTER_INLINE_LAMBDA -> uint64_t {
    const VD x0 = x[0], y0 = y[0];
    VD x1 = x[1], y1 = y[1], x2 = x[2], y2 = y[2];
    const VD area2 = hn::Sub(hn::Mul(hn::Sub(x1, x0), hn::Sub(y2, y0)),
                             hn::Mul(hn::Sub(x2, x0), hn::Sub(y1, y0)));
    const MD back = hn::Lt(area2, zero); // clockwise: rasterised counter-clockwise
    MD culled = hn::Eq(area2, zero);
    if (cull)
      culled = hn::Or(culled, back);
    const uint64_t culledBits = maskBits(dd, culled) & candidates;
    counts.setup.culled += static_cast<uint64_t>(std::popcount(culledBits));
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
    uint64_t kept = candidates & ~culledBits & ~maskBits(dd, empty);
    if (!kept)
      return kept;
    const VI boxI[4] = {hn::DemoteTo(di, minX), hn::DemoteTo(di, minY), hn::DemoteTo(di, maxX),
                        hn::DemoteTo(di, maxY)};
    for (int k = 0; k < 4; ++k)
      hn::Store(boxI[k], di, rec.box[k]);
    VD z[3], w[3], b1[3], b2[3];
    zwb(z, w, b1, b2);
    // A back face drawn: corners 1 and 2 swap places.
    auto swap = [&](VD& a, VD& b) {
      const VD t = hn::IfThenElse(back, b, a);
      b = hn::IfThenElse(back, a, b);
      a = t;
    };
    swap(x1, x2);
    swap(y1, y2);
    swap(z[1], z[2]);
    swap(w[1], w[2]);
    swap(b1[1], b1[2]);
    swap(b2[1], b2[2]);
    // Edge e from corner e to corner e + 1: E = dx (y - Ya) - dy (x - Xa) >= 0 inside.
    const VD xs[3] = {x0, x1, x2}, ys[3] = {y0, y1, y2};
    VD ea[3], eb[3], ek[3];
    VI edgeAI[3], edgeBI[3];
    VL edgeKI[3];
    const VD smallEdge = hn::Set(dd, kSmallEdge);
    const VD toInt64 = hn::Set(dd, kRoundShift);
    MD shortEdges = hn::Eq(zero, zero);
    for (int e = 0; e < 3; ++e) {
      const VD xa = xs[e], ya = ys[e], xb = xs[(e + 1) % 3], yb = ys[(e + 1) % 3];
      const VD dx = hn::Sub(xb, xa), dy = hn::Sub(yb, ya);
      const VD a = hn::Neg(dy), b = dx;
      const VD c = hn::Sub(hn::Mul(dy, xa), hn::Mul(dx, ya));
      const MD topLeft = hn::Or(hn::Lt(dy, zero), hn::And(hn::Eq(dy, zero), hn::Lt(dx, zero)));
      const VD k =
          hn::Sub(hn::Add(hn::Mul(half, hn::Add(a, b)), c), hn::IfThenZeroElse(topLeft, one));
      ea[e] = a;
      eb[e] = b;
      ek[e] = hn::Floor(hn::Mul(k, toPixels));
      edgeAI[e] = hn::DemoteTo(di, a);
      edgeBI[e] = hn::DemoteTo(di, b);
      // ek is an integer below 2^41 in magnitude, so the low bits of ek + kRoundShift are ek,
      // exactly (a cheaper conversion than ConvertTo's, whose fix-up for values beyond int64 is
      // never needed).
      edgeKI[e] = hn::Sub(hn::BitCast(dl, hn::Add(ek[e], toInt64)), hn::BitCast(dl, toInt64));
      shortEdges = hn::And(shortEdges,
                           hn::And(hn::Lt(hn::Abs(a), smallEdge), hn::Lt(hn::Abs(b), smallEdge)));
      hn::Store(edgeAI[e], di, rec.edgeA[e]);
      hn::Store(edgeBI[e], di, rec.edgeB[e]);
      hn::Store(edgeKI[e], dl, rec.edgeK[e]);
    }
    // A box of at most kFewCentres centres: each tested (F exact in a double lane, below
    // 2^50); a triangle covering none of them is dropped, as setup.cpp drops it.
    const VD bw = hn::Add(hn::Sub(maxX, minX), one), bh = hn::Add(hn::Sub(maxY, minY), one);
    const VD centres = hn::Mul(bw, bh);
    auto covers = hn::Lt(centres, zero); // none yet
    for (int c = 0; c < kFewCentres; ++c) {
      const VD kc = hn::Set(dd, c);
      // Centre c of the box, row j = floor(c / w) and column i = c - j w, with no division: j
      // counts the m in 1..c with m w <= c, that is w <= floor(c / m) (w >= 1 in every lane
      // kept).
      VD j = zero;
      for (int m = 1; m <= c; ++m)
        j = hn::Add(j, hn::IfThenElseZero(hn::Le(bw, hn::Set(dd, c / m)), one));
      const VD i = hn::Sub(kc, hn::Mul(j, bw));
      const VD px = hn::Add(minX, i), py = hn::Add(minY, j);
      auto centreIn = hn::Lt(kc, centres);
      for (int e = 0; e < 3; ++e)
        centreIn =
            hn::And(centreIn,
                    hn::Ge(hn::Add(hn::Add(hn::Mul(ea[e], px), hn::Mul(eb[e], py)), ek[e]), zero));
      covers = hn::Or(covers, centreIn);
    }
    const MD few = hn::Le(centres, hn::Set(dd, kFewCentres));
    kept &= ~maskBits(dd, hn::AndNot(covers, few));
    // The planes through the snapped corners, relative to the box's first centre.
    const VD px0 = hn::Mul(x0, toPixels), py0 = hn::Mul(y0, toPixels);
    const VD d1x = hn::Sub(hn::Mul(x1, toPixels), px0), d1y = hn::Sub(hn::Mul(y1, toPixels), py0);
    const VD d2x = hn::Sub(hn::Mul(x2, toPixels), px0), d2y = hn::Sub(hn::Mul(y2, toPixels), py0);
    const VD invDet = hn::Div(one, hn::Sub(hn::Mul(d1x, d2y), hn::Mul(d2x, d1y)));
    const VD rx = hn::Sub(minX, px0), ry = hn::Sub(minY, py0);
    // A plane's p[0], p[1], p[2] in single precision, as the bits of 32-bit lanes.
    VI p[4][3];
    auto fit = [&](const VD(&f)[3], VI* q) {
      const VD dv1 = hn::Sub(f[1], f[0]), dv2 = hn::Sub(f[2], f[0]);
      const VD a = hn::Mul(hn::Sub(hn::Mul(dv1, d2y), hn::Mul(dv2, d1y)), invDet);
      const VD b = hn::Mul(hn::Sub(hn::Mul(dv2, d1x), hn::Mul(dv1, d2x)), invDet);
      q[0] = hn::BitCast(di, hn::DemoteTo(df, a));
      q[1] = hn::BitCast(di, hn::DemoteTo(df, b));
      q[2] =
          hn::BitCast(di, hn::DemoteTo(df, hn::Add(hn::Add(f[0], hn::Mul(a, rx)), hn::Mul(b, ry))));
    };
    fit(z, p[0]);
    fit(w, p[1]);
    fit(b1, p[2]);
    fit(b2, p[3]);
    // The records, chunk by chunk (the field offsets are asserted above): A, B[0]; B[1] and
    // B[2], K[0]; K[1], K[2]; the box as two pairs of int16, depth[0..1]; depth[2], 1 / w;
    // b1 / w; b2 / w, the triangle and whether its edges are small; the vertex indices.
    const VI lo16 = hn::Set(di, 0xFFFF);
    auto pair16 = [&](VI a, VI b) { return hn::Or(hn::And(a, lo16), hn::ShiftLeft<16>(b)); };
    const VL lo32 = hn::Set(dl, 0xFFFFFFFFll);
    const VL bPair = hn::Or(hn::And(hn::PromoteTo(dl, edgeBI[1]), lo32),
                            hn::ShiftLeft<32>(hn::PromoteTo(dl, edgeBI[2])));
    auto chunk32 = [&](int c) { return reinterpret_cast<int32_t*>(rec.chunks[c]); };
    auto chunk64 = [&](int c) { return reinterpret_cast<int64_t*>(rec.chunks[c]); };
    hn::StoreInterleaved4(edgeAI[0], edgeAI[1], edgeAI[2], edgeBI[0], di, chunk32(0));
    hn::StoreInterleaved2(bPair, edgeKI[0], dl, chunk64(1));
    hn::StoreInterleaved2(edgeKI[1], edgeKI[2], dl, chunk64(2));
    hn::StoreInterleaved4(pair16(boxI[0], boxI[1]), pair16(boxI[2], boxI[3]), p[0][0], p[0][1], di,
                          chunk32(3));
    hn::StoreInterleaved4(p[0][2], p[1][0], p[1][1], p[1][2], di, chunk32(4));
    hn::StoreInterleaved4(p[2][0], p[2][1], p[2][2], p[3][0], di, chunk32(5));
    hn::StoreInterleaved4(p[3][1], p[3][2], triangles,
                          hn::DemoteTo(di, hn::IfThenElseZero(shortEdges, one)), di, chunk32(6));
    hn::StoreInterleaved4(vi[0], vi[1], vi[2], hn::Zero(di), di, chunk32(7));
    return kept;
  };

  // A corner or a cut point of a clipped triangle, in lanes: snapped window position (as doubles),
  // window depth, 1 / w, and the barycentric coordinates b1 and b2 in the submitted triangle as
  // the clipper's fans carry them (in single precision).
  struct LaneVertex {
    VD x, y, z, w, b1, b2;
  };
  auto select = [&](MD m, const LaneVertex& a, const LaneVertex& b) {
    return LaneVertex{hn::IfThenElse(m, a.x, b.x),   hn::IfThenElse(m, a.y, b.y),
                      hn::IfThenElse(m, a.z, b.z),   hn::IfThenElse(m, a.w, b.w),
                      hn::IfThenElse(m, a.b1, b.b1), hn::IfThenElse(m, a.b2, b.b2)};
  };
  auto onlyIn = [&](MD m, const LaneVertex& a) {
    return LaneVertex{hn::IfThenElseZero(m, a.x),  hn::IfThenElseZero(m, a.y),
                      hn::IfThenElseZero(m, a.z),  hn::IfThenElseZero(m, a.w),
                      hn::IfThenElseZero(m, a.b1), hn::IfThenElseZero(m, a.b2)};
  };
  // Sets up fan f (three lane vertices) of the lanes `candidates` into rec.
  auto setupFan = [&](uint64_t candidates, const LaneVertex(&f)[3], VI triangles, const VI(&vi)[3],
                      LaneRecords& rec) {
    const VD x[3] = {f[0].x, f[1].x, f[2].x}, y[3] = {f[0].y, f[1].y, f[2].y};
    return setupLanes(
        candidates, x, y,
        [&](VD* z, VD* w, VD* b1, VD* b2) {
          for (int k = 0; k < 3; ++k) {
            z[k] = f[k].z;
            w[k] = f[k].w;
            b1[k] = hn::Mul(f[k].b1, f[k].w); // setupOne's double(bary.y) * (1 / w)
            b2[k] = hn::Mul(f[k].b2, f[k].w);
          }
        },
        triangles, vi, rec);
  };
  auto roundToFloat = [&](VD v) { return hn::PromoteTo(dd, hn::DemoteTo(df, v)); };

  // No vertex outside a plane (nor of infinite or NaN coordinates): every triangle is inside.
  const bool allInside = v.outcodesOr == 0;
  for (uint32_t g = first; g < last; g += static_cast<uint32_t>(N)) {
    const size_t count = std::min<size_t>(N, last - g);
    const uint32_t* idxs = &draw.indices[3 * size_t(g)];
    if (count < N) {
      std::copy_n(idxs, 3 * count, tri);
      idxs = tri;
    }
    VU i0, i1, i2;
    hn::LoadInterleaved3(du, idxs, i0, i1, i2);
    const VU maxIndex = hn::Max(hn::Max(i0, i1), i2);
    if (!hn::AllTrue(du, hn::Lt(maxIndex, hn::Set(du, static_cast<uint32_t>(nVertices)))))
      for (size_t l = 0; l < count; ++l) { // the first triangle with an index out of range
        const uint32_t m = std::max({idxs[3 * l], idxs[3 * l + 1], idxs[3 * l + 2]});
        if (m >= nVertices)
          indexOutOfRange(clipped, m, nVertices);
      }
    const VI vi[3] = {hn::BitCast(di, i0), hn::BitCast(di, i1), hn::BitCast(di, i2)};
    const VI triangles = hn::BitCast(di, hn::Add(hn::Iota(du, 0), hn::Set(du, g)));
    // The corners' outcodes, unless none is set in the draw, and below their positions, read lane
    // by lane into arrays and loaded as vectors: faster here than their nine gathers on this
    // machine's CPU (AMD Zen 5), though a gather alone is not the slower (bench/gather_bench);
    // these loads seem to overlap the group's other work better. The depth and 1 / w read so were
    // no faster, and are gathered (the fifth sitting, docs/benchmarks.md).
    const uint64_t valid = (uint64_t(1) << count) - 1;
    uint64_t insideBits = valid, clipBits = 0;
    HWY_ALIGN uint32_t codes[3][kMaxN];
    if (!allInside) {
      for (size_t l = 0; l < N; ++l)
        for (int k = 0; k < 3; ++k)
          codes[k][l] = v.outcodes[idxs[3 * l + k]];
      const VU c0 = hn::Load(du, codes[0]), c1 = hn::Load(du, codes[1]),
               c2 = hn::Load(du, codes[2]);
      const VU any = hn::Or(hn::Or(c0, c1), c2);
      const auto rejected = hn::Or(hn::Ne(hn::And(hn::And(c0, c1), c2), hn::Zero(du)),
                                   hn::Ne(hn::And(any, notFinite), hn::Zero(du)));
      insideBits = maskBits(du, hn::Eq(any, hn::Zero(du))) & valid;
      clipBits = valid & ~insideBits & ~maskBits(du, rejected);
    }
    counts.afterClip += static_cast<uint64_t>(std::popcount(insideBits));
    if (insideBits == 0 && clipBits == 0)
      continue;

    uint64_t kept = 0;
    if (insideBits) {
      // The snapped positions (valid for vertices inside every plane; finite for all).
      // Each corner's x and y (8 bytes, as the vertex stage wrote them), split by one interleaved
      // load.
      HWY_ALIGN int32_t corner[3][2 * kMaxN];
      for (size_t l = 0; l < N; ++l)
        for (int k = 0; k < 3; ++k)
          std::memcpy(&corner[k][2 * l], &v.projected[idxs[3 * l + k]].XY, 8);
      VD x[3], y[3];
      for (int k = 0; k < 3; ++k) {
        VI X, Y;
        hn::LoadInterleaved2(di, corner[k], X, Y);
        x[k] = hn::PromoteTo(dd, X);
        y[k] = hn::PromoteTo(dd, Y);
      }
      kept = setupLanes(
          insideBits, x, y,
          [&](VD* z, VD* w, VD* b1, VD* b2) {
            // Window depth and 1 / w of each corner.
            auto zw = [&](VI vk, int k) {
              const VL i = hn::PromoteTo(dl, vk);
              return hn::GatherIndex(dd, zwBase,
                                     hn::Add(hn::Add(hn::ShiftLeft<1>(i), i), hn::Set(dl, k)));
            };
            for (int k = 0; k < 3; ++k) {
              z[k] = zw(vi[k], 0);
              w[k] = zw(vi[k], 1);
            }
            // b1 / w and b2 / w of the corners: corner 1 has b1 = 1, corner 2 has b2 = 1.
            const VD zw0 = hn::Mul(zero, w[0]);
            b1[0] = zw0;
            b1[1] = w[1];
            b1[2] = hn::Mul(zero, w[2]);
            b2[0] = zw0;
            b2[1] = hn::Mul(zero, w[1]);
            b2[2] = w[2];
          },
          triangles, vi, lanes);
    }

    // The triangles that one user plane alone cuts (all but a few of the paper's scene's clipped
    // ones), clipped in lanes: the clipper's polygon (clip.cpp) is then the corners inside and two
    // cut points, a triangle or a quad, whose fans are set up in lanes as setupClipped sets them
    // up, bit for bit. A cut point is taken from the edge's end nearer the plane, as intersect
    // takes it; an edge whose ends are equally near (intersect's tie, broken by its lexicographic
    // order) leaves its triangle to the clipper.
    uint64_t oneBits = 0, quadBits = 0, keptA = 0, keptB = 0;
    for (uint64_t b = clipBits; b; b &= b - 1) {
      const size_t l = static_cast<size_t>(std::countr_zero(b));
      const uint32_t any = codes[0][l] | codes[1][l] | codes[2][l];
      if (std::has_single_bit(any) && any >= (1u << kFirstUserPlane))
        oneBits |= uint64_t(1) << l;
    }
    if (oneBits) {
      HWY_ALIGN double dist[3][kMaxN] = {}, clip[3][4][kMaxN] = {}, zc[3][kMaxN] = {},
                       wc[3][kMaxN] = {};
      HWY_ALIGN int32_t xc[3][kMaxN] = {}, yc[3][kMaxN] = {};
      for (uint64_t b = oneBits; b; b &= b - 1) {
        const size_t l = static_cast<size_t>(std::countr_zero(b));
        const uint32_t any = codes[0][l] | codes[1][l] | codes[2][l];
        const size_t plane = static_cast<size_t>(std::countr_zero(any) - kFirstUserPlane);
        for (int k = 0; k < 3; ++k) {
          const uint32_t i = idxs[3 * l + k];
          dist[k][l] = v.planeDistances[plane * nVertices + i];
          for (int c = 0; c < 4; ++c)
            clip[k][c][l] = v.clip[i][c];
          const ProjectedVertex& pv = v.projected[i]; // valid for the corners inside
          xc[k][l] = pv.XY.x;
          yc[k][l] = pv.XY.y;
          zc[k][l] = pv.z;
          wc[k][l] = pv.invW;
        }
      }
      VD d[3];
      MD inside[3];
      LaneVertex corner[3];
      for (int k = 0; k < 3; ++k) {
        d[k] = hn::Load(dd, dist[k]);
        inside[k] = hn::Ge(d[k], zero);
        corner[k] = {hn::PromoteTo(dd, hn::Load(di, xc[k])),
                     hn::PromoteTo(dd, hn::Load(di, yc[k])),
                     hn::Load(dd, zc[k]),
                     hn::Load(dd, wc[k]),
                     hn::Set(dd, kCornerBary[k].y),
                     hn::Set(dd, kCornerBary[k].z)};
      }
      // The cut point of edge k -> k + 1 (where its ends are on either side), as intersect and
      // toWindow compute it.
      LaneVertex cut[3];
      MD tie = hn::Lt(zero, zero);
      for (int k = 0; k < 3; ++k) {
        const int k1 = (k + 1) % 3;
        const MD crosses = hn::Xor(inside[k], inside[k1]);
        const VD da = hn::Abs(d[k]), db = hn::Abs(d[k1]);
        tie = hn::Or(tie, hn::And(crosses, hn::Eq(da, db)));
        const MD fromB = hn::Lt(db, da); // the near end, where the cut is taken from
        const VD dn = hn::IfThenElse(fromB, d[k1], d[k]), dfar = hn::IfThenElse(fromB, d[k], d[k1]);
        const VD t = hn::Div(dn, hn::Sub(dn, dfar));
        VD c[4];
        for (int j = 0; j < 4; ++j) {
          const VD a = hn::Load(dd, clip[k][j]), b = hn::Load(dd, clip[k1][j]);
          const VD na = hn::IfThenElse(fromB, b, a), fb = hn::IfThenElse(fromB, a, b);
          c[j] = roundToFloat(hn::Add(na, hn::Mul(t, hn::Sub(fb, na))));
        }
        auto lerpBary = [&](float a, float b) {
          const VD na = hn::IfThenElse(fromB, hn::Set(dd, b), hn::Set(dd, a));
          const VD fb = hn::IfThenElse(fromB, hn::Set(dd, a), hn::Set(dd, b));
          return roundToFloat(hn::Add(na, hn::Mul(t, hn::Sub(fb, na))));
        };
        const auto w = toWindowLanes(dd, c[0], c[1], c[2], c[3], vp);
        cut[k] = {w.x,
                  w.y,
                  w.z,
                  w.invW,
                  lerpBary(kCornerBary[k].y, kCornerBary[k1].y),
                  lerpBary(kCornerBary[k].z, kCornerBary[k1].z)};
      }
      oneBits &= ~maskBits(dd, tie);
      // The clipper's polygon (its vertices in its order: corners c, cut points x) and its fans
      // from its first vertex, by which corners are inside:
      //   0: c0 x01 x20        0 1: c0 c1 x12 x20   fans (c0 c1 x12) (c0 x12 x20)
      //   1: x01 c1 x12        0 2: c0 x01 x12 c2   fans (c0 x01 x12) (c0 x12 c2)
      //   2: x12 c2 x20        1 2: x01 c1 c2 x20   fans (x01 c1 c2) (x01 c2 x20)
      // Lanes not clipped here get fans of zeros (no area: never candidates).
      const MD in0 = inside[0], in1 = inside[1], in2 = inside[2];
      const MD two = hn::Or(hn::And(in0, hn::Or(in1, in2)), hn::And(in1, in2)); // a quad
      const MD only0 = hn::AndNot(in1, hn::AndNot(in2, in0));
      const MD only1 = hn::AndNot(in0, hn::AndNot(in2, in1));
      const MD in01 = hn::AndNot(in2, hn::And(in0, in1));
      const MD in02 = hn::AndNot(in1, hn::And(in0, in2));
      const MD inA = maskOf(dd, oneBits), inB = hn::And(inA, two);
      // Fan A, vertex 0: c0 when corner 0 is inside, else x01 when corner 1 is, else x12.
      const LaneVertex a0 = select(in0, corner[0], select(in1, cut[0], cut[1]));
      // Vertex 1: x01 (0; 0 2), c1 (1; 0 1; 1 2), c2 (2).
      const LaneVertex a1 = select(hn::Or(only0, in02), cut[0], select(in1, corner[1], corner[2]));
      // Vertex 2: x20 (0; 2), x12 (1; 0 1; 0 2), c2 (1 2).
      const LaneVertex a2 = select(hn::Or(only0, hn::And(in2, hn::Not(two))), cut[2],
                                   select(hn::Or(only1, hn::Or(in01, in02)), cut[1], corner[2]));
      // Fan B (a quad's second): c0 x12 x20 (0 1), c0 x12 c2 (0 2), x01 c2 x20 (1 2).
      const LaneVertex b0 = select(in0, corner[0], cut[0]);
      const LaneVertex b1 = select(in0, cut[1], corner[2]);
      const LaneVertex b2 = select(in02, corner[2], cut[2]);
      const LaneVertex fanVerticesA[3] = {onlyIn(inA, a0), onlyIn(inA, a1), onlyIn(inA, a2)};
      const LaneVertex fanVerticesB[3] = {onlyIn(inB, b0), onlyIn(inB, b1), onlyIn(inB, b2)};
      quadBits = oneBits & maskBits(dd, two);
      clipped.needClipping += static_cast<uint64_t>(std::popcount(oneBits));
      counts.clippedInLanes += static_cast<uint64_t>(std::popcount(oneBits));
      counts.afterClip += static_cast<uint64_t>(std::popcount(oneBits) + std::popcount(quadBits));
      if (oneBits) {
        keptA = setupFan(oneBits, fanVerticesA, triangles, vi, fanA);
        if (quadBits)
          keptB = setupFan(quadBits, fanVerticesB, triangles, vi, fanB);
      }
      clipBits &= ~oneBits;
    }

    // The kept lanes and the clipper's fans, in submission order.
    for (uint64_t b = kept | clipBits | oneBits; b; b &= b - 1) {
      const size_t l = static_cast<size_t>(std::countr_zero(b));
      const uint32_t t = g + static_cast<uint32_t>(l);
      if (oneBits >> l & 1) {
        if (keptA >> l & 1)
          emitLane(fanA, l);
        if (keptB >> l & 1)
          emitLane(fanB, l);
      } else if (clipBits >> l & 1) {
        const size_t before = clipped.refs.size();
        clipTriangle(draw, v, vp, t, &draw.indices[3 * size_t(t)], clipped);
        counts.afterClip += clipped.refs.size() - before;
        for (size_t r = before; r < clipped.refs.size(); ++r)
          if (setupClipped(clipped.clipped[clipped.refs[r].clipped], cull, vp, s, counts.setup))
            emit(t);
      } else {
        emitLane(lanes, l);
      }
    }
  }
  streamingDone();
  return n;
}

} // namespace raster::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif
