// depth: the window depth of each lane's pixel centre, from the triangle's depth plane,
// and the depth test. Compiled once per SIMD target (see kernels.cpp).
#if defined(RASTER_DEPTH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef RASTER_DEPTH_INL_H_
#undef RASTER_DEPTH_INL_H_
#else
#define RASTER_DEPTH_INL_H_
#endif

#include <hwy/highway.h>

#include <raster/draw.h>

HWY_BEFORE_NAMESPACE();
namespace raster::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// p[0] x + p[1] y + p[2], in this order, with no fused multiply-add: every target
// rounds the same way.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V evalPlane(D d, const float p[3], V x, V y) {
  return hn::Add(hn::Add(hn::Mul(hn::Set(d, p[0]), x), hn::Mul(hn::Set(d, p[1]), y)),
                 hn::Set(d, p[2]));
}

// Window depth at the lanes' pixel centres, clamped to [0, 1] as GL clamps to the depth range.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V depthAt(D d, const float plane[3], V x, V y) {
  return hn::Min(hn::Max(evalPlane(d, plane, x, y), hn::Zero(d)), hn::Set(d, 1.0f));
}

template <class D, class V = hn::Vec<D>>
HWY_INLINE hn::Mask<D> depthPasses(D d, DepthFunc f, V z, V stored) {
  switch (f) {
  case DepthFunc::Never:
    return hn::FirstN(d, 0);
  case DepthFunc::Less:
    return hn::Lt(z, stored);
  case DepthFunc::Equal:
    return hn::Eq(z, stored);
  case DepthFunc::LessEqual:
    return hn::Le(z, stored);
  case DepthFunc::Greater:
    return hn::Gt(z, stored);
  case DepthFunc::NotEqual: // unordered, as C++'s != (Highway's Ne is ordered on some targets)
    return hn::Not(hn::Eq(z, stored));
  case DepthFunc::GreaterEqual:
    return hn::Ge(z, stored);
  case DepthFunc::Always:
    break;
  }
  return hn::FirstN(d, hn::Lanes(d));
}

// depthPasses for one pixel: the same comparison, in a one-lane vector.
inline bool depthPassesOne(DepthFunc f, float z, float stored) {
  const hn::CappedTag<float, 1> d1;
  return hn::AllTrue(d1, depthPasses(d1, f, hn::Set(d1, z), hn::Set(d1, stored)));
}

} // namespace raster::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif
