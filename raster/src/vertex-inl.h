// vertex: object space -> clip space, user-plane distances, outcodes and, for the
// vertices inside every plane, the perspective divide, viewport transform and snap to
// the sub-pixel grid; one vertex per double lane. Compiled once per SIMD target (see
// kernels.cpp). Every operation is the IEEE single- or double-precision operation of
// toWindow (vertex.cpp) in the same order, with no fused multiply-add, so all targets
// and the clipper's scalar toWindow agree bit for bit: an edge that one triangle clips
// and its neighbour does not stays watertight.
#if defined(RASTER_VERTEX_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef RASTER_VERTEX_INL_H_
#undef RASTER_VERTEX_INL_H_
#else
#define RASTER_VERTEX_INL_H_
#endif

#include <algorithm>
#include <cstring>

#include <hwy/highway.h>

#include "stages.h"

HWY_BEFORE_NAMESPACE();
namespace raster::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// A vertex's place in the window, in double lanes: the sub-pixel position snapped (an integer, as
// a double), the window depth and 1 / w.
template <class DD>
struct WindowLanes {
  hn::Vec<DD> x, y, z, invW;
};

// toWindow (vertex.cpp) in double lanes, from clip coordinates of single precision (widened): the
// perspective divide, the viewport transform, and the snap, clamped to +-2^23 sub-pixels and
// rounded to the nearest integer, ties to even, by 1.5 * 2^52. The vertex stage's and the lane
// clipper's (setup-inl.h).
template <class DD, class VD = hn::Vec<DD>>
HWY_INLINE WindowLanes<DD> toWindowLanes(DD dd, VD cx, VD cy, VD cz, VD cw, const Viewport& vp) {
  const VD one = hn::Set(dd, 1.0);
  const VD sub = hn::Set(dd, static_cast<double>(kSubPixels));
  auto snap = [&](VD v) {
    const VD c = hn::Min(hn::Max(v, hn::Set(dd, -8388608.0)), hn::Set(dd, 8388608.0));
    const VD shift = hn::Set(dd, kRoundShift);
    return hn::Sub(hn::Add(c, shift), shift);
  };
  WindowLanes<DD> w;
  w.invW = hn::Div(one, cw);
  w.x = snap(hn::Mul(hn::Mul(hn::Add(hn::Mul(cx, w.invW), one), hn::Set(dd, 0.5 * vp.width)), sub));
  w.y =
      snap(hn::Mul(hn::Mul(hn::Add(hn::Mul(cy, w.invW), one), hn::Set(dd, 0.5 * vp.height)), sub));
  w.z = hn::Mul(hn::Add(hn::Mul(cz, w.invW), one), hn::Set(dd, 0.5));
  return w;
}

inline uint32_t transformVerticesImpl(const DrawCall& draw, const Viewport& vp, size_t first,
                                      size_t last, TransformedVertices& out) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<float, decltype(dd)> df; // as many float lanes as double lanes
  const hn::Rebind<int32_t, decltype(dd)> di;
  const hn::Rebind<uint32_t, decltype(dd)> du;
  using VF = hn::Vec<decltype(df)>;
  using VD = hn::Vec<decltype(dd)>;
  using VU = hn::Vec<decltype(du)>;
  const hn::Rebind<uint64_t, decltype(dd)> du64;
  using VU64 = hn::Vec<decltype(du64)>;
  constexpr size_t kMaxN = HWY_MAX_BYTES / sizeof(double);
  const size_t N = hn::Lanes(dd);
  if (first >= last)
    return 0;

  const glm::mat4 m(draw.clipFromObject);
  // User planes in object space: dot(plane, eyeFromObject p) = dot(plane * eyeFromObject, p).
  glm::vec4 planes[kMaxClipPlanes];
  for (int i = 0; i < kMaxClipPlanes; ++i)
    planes[i] = glm::vec4(draw.clipPlanes[i] * draw.eyeFromObject);
  const size_t stride = draw.positions.size(); // planeDistances is plane-major
  // The planes up to the last enabled one (stages.h); a disabled one among them is 0.
  const int nUser = userPlaneCount(draw.clipPlaneMask);

  // c = m[0] x + m[1] y + m[2] z + m[3], component by component, in glm's order.
  auto row = [&](int r, VF x, VF y, VF z) {
    return hn::Add(
        hn::Add(hn::Add(hn::Mul(hn::Set(df, m[0][r]), x), hn::Mul(hn::Set(df, m[1][r]), y)),
                hn::Mul(hn::Set(df, m[2][r]), z)),
        hn::Set(df, m[3][r]));
  };
  auto bit = [&](hn::Mask<decltype(df)> outside, uint32_t b) {
    return hn::IfThenElseZero(hn::RebindMask(du, outside), hn::Set(du, b));
  };

  // One group of N vertices: positions from pos, results to the given places; returns the
  // outcodes.
  auto group = [&](const float* pos, float* clip, uint32_t* codes, float* const* dist,
                   ProjectedVertex* proj) {
    VF px, py, pz;
    hn::LoadInterleaved3(df, pos, px, py, pz);
    const VF cx = row(0, px, py, pz), cy = row(1, px, py, pz), cz = row(2, px, py, pz),
             cw = row(3, px, py, pz);
    hn::StoreInterleaved4(cx, cy, cz, cw, df, clip);
    VU code = bit(hn::Lt(cx, hn::Mul(hn::Set(df, -vp.guardX), cw)), kGuardLeft);
    code = hn::Or(code, bit(hn::Gt(cx, hn::Mul(hn::Set(df, vp.guardX), cw)), kGuardRight));
    code = hn::Or(code, bit(hn::Lt(cy, hn::Mul(hn::Set(df, -vp.guardY), cw)), kGuardBottom));
    code = hn::Or(code, bit(hn::Gt(cy, hn::Mul(hn::Set(df, vp.guardY), cw)), kGuardTop));
    code = hn::Or(code, bit(hn::Lt(cz, hn::Neg(cw)), kNear));
    code = hn::Or(code, bit(hn::Gt(cz, cw), kFar));
    code = hn::Or(code, bit(hn::Not(hn::Ge(cw, hn::Set(df, kMinW))), kPositiveW)); // NaN too
    // A vertex whose clip coordinates or plane distances overflowed (or were NaN) is not
    // drawn: no intersection with it would be finite.
    auto finite = hn::And(hn::And(hn::IsFinite(cx), hn::IsFinite(cy)),
                          hn::And(hn::IsFinite(cz), hn::IsFinite(cw)));
    for (int i = 0; i < nUser; ++i) {
      if (!(draw.clipPlaneMask & (1u << i))) {
        hn::StoreU(hn::Zero(df), df, dist[i]); // a disabled plane: 0, as ever
        continue;
      }
      const glm::vec4& pl = planes[i];
      const VF d =
          hn::Add(hn::Add(hn::Add(hn::Mul(hn::Set(df, pl.x), px), hn::Mul(hn::Set(df, pl.y), py)),
                          hn::Mul(hn::Set(df, pl.z), pz)),
                  hn::Set(df, pl.w));
      hn::StoreU(d, df, dist[i]);
      code = hn::Or(code, bit(hn::Not(hn::Ge(d, hn::Zero(df))), 1u << (kFirstUserPlane + i)));
      finite = hn::And(finite, hn::IsFinite(d));
    }
    code = hn::Or(code, bit(hn::Not(finite), kNotFinite));
    hn::StoreU(code, du, codes);

    // toWindow, in double.
    const auto w = toWindowLanes(dd, hn::PromoteTo(dd, cx), hn::PromoteTo(dd, cy),
                                 hn::PromoteTo(dd, cz), hn::PromoteTo(dd, cw), vp);
    // Valid where the code is 0 (stages.h); nothing reads the other lanes. The records as three
    // 64-bit fields: X and Y, z, 1 / w.
    auto widen = [&](VD x) { return hn::PromoteTo(du64, hn::BitCast(du, hn::DemoteTo(di, x))); };
    const VU64 xy = hn::Or(widen(w.x), hn::ShiftLeft<32>(widen(w.y)));
    hn::StoreInterleaved3(xy, hn::BitCast(du64, w.z), hn::BitCast(du64, w.invW), du64,
                          reinterpret_cast<uint64_t*>(proj));
    return code;
  };

  float* clipOut = &out.clip[0].x;
  float* dist[kMaxClipPlanes];
  size_t v = first;
  VU anyCode = hn::Zero(du); // the OR of the groups' outcodes
  for (; v + N <= last; v += N) {
    for (int i = 0; i < nUser; ++i)
      dist[i] = out.planeDistances.data() + i * stride + v;
    anyCode = hn::Or(anyCode, group(&draw.positions[v].x, clipOut + 4 * v, out.outcodes.data() + v,
                                    dist, out.projected.data() + v));
  }
  HWY_ALIGN uint32_t codes[kMaxN];
  hn::Store(anyCode, du, codes);
  uint32_t any = 0;
  for (size_t l = 0; l < N; ++l)
    any |= codes[l];
  if (v == last)
    return any;
  // The last, partial group through local arrays (padded with the origin).
  const size_t n = last - v;
  HWY_ALIGN float pos[3 * kMaxN] = {}, clip[4 * kMaxN], distT[kMaxClipPlanes][kMaxN];
  HWY_ALIGN ProjectedVertex proj[kMaxN];
  std::memcpy(pos, &draw.positions[v].x, n * 3 * sizeof(float));
  float* distP[kMaxClipPlanes];
  for (int i = 0; i < kMaxClipPlanes; ++i)
    distP[i] = distT[i];
  group(pos, clip, codes, distP, proj);
  std::memcpy(clipOut + 4 * v, clip, n * 4 * sizeof(float));
  for (int i = 0; i < nUser; ++i)
    std::memcpy(out.planeDistances.data() + i * stride + v, distT[i], n * sizeof(float));
  std::memcpy(out.outcodes.data() + v, codes, n * sizeof(uint32_t));
  std::memcpy(out.projected.data() + v, proj, n * sizeof(ProjectedVertex));
  for (size_t l = 0; l < n; ++l) // the padding's lanes left out
    any |= codes[l];
  return any;
}

} // namespace raster::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif
