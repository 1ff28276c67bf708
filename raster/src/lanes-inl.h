// Small helpers shared by the per-target stage kernels. Compiled once per SIMD target (see
// kernels.cpp).
#if defined(RASTER_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef RASTER_LANES_INL_H_
#undef RASTER_LANES_INL_H_
#else
#define RASTER_LANES_INL_H_
#endif

#include <cstdint>

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace raster::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The mask's lanes as bits, lane i at bit i (at most 64 lanes).
template <class D>
HWY_INLINE uint64_t maskBits(D d, hn::Mask<D> m) {
  static_assert(HWY_MAX_BYTES / sizeof(hn::TFromD<D>) <= 64, "at most 64 lanes");
  uint8_t bytes[8] = {};
  hn::StoreMaskBits(d, m, bytes);
  uint64_t bits = 0;
  for (size_t b = 0; b < (hn::Lanes(d) + 7) / 8; ++b)
    bits |= uint64_t(bytes[b]) << (8 * b);
  return bits;
}

// The inverse of maskBits: lane i set where bit i is.
template <class D>
HWY_INLINE hn::Mask<D> maskOf(D d, uint64_t bits) {
  uint8_t bytes[8];
  for (int b = 0; b < 8; ++b)
    bytes[b] = static_cast<uint8_t>(bits >> (8 * b));
  return hn::LoadMaskBits(d, bytes);
}

} // namespace raster::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif
