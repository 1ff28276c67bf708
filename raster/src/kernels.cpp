// The rasteriser's SIMD kernels, compiled once per Highway target by foreach_target:
// HWY_SCALAR (the one-lane reference), SSE4, AVX2 and AVX3 (AVX-512). The sources are
// the stage files vertex-inl.h, setup-inl.h, rasterize-inl.h, depth-inl.h and shade-inl.h. CMake
// sets HWY_BROKEN_EMU128 so that the portable baseline is always the one-lane HWY_SCALAR, whatever
// the compiler, and leaves SSSE3 out.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels.cpp"
#include <hwy/foreach_target.h> // IWYU pragma: keep
#include <hwy/highway.h>

#include "rasterize-inl.h"
#include "setup-inl.h"
#include "vertex-inl.h"

HWY_BEFORE_NAMESPACE();
namespace raster::detail::HWY_NAMESPACE {

uint64_t rasterizeBin(const TriangleSetup* setups, std::span<const uint32_t> bin,
                      const DrawCall& draw, ShadeInputs in, const TileRect& rect, Framebuffer& fb) {
  return rasterizeBinImpl(setups, bin, draw, in, rect, fb);
}

uint64_t rasterizeBinAnyState(const TriangleSetup* setups, std::span<const uint32_t> bin,
                              const DrawCall& draw, ShadeInputs in, const TileRect& rect,
                              Framebuffer& fb) {
  return rasterizeBinT<false>(setups, bin, draw, in, rect, fb);
}

uint32_t transformVertices(const DrawCall& draw, const Viewport& vp, size_t first, size_t last,
                           TransformedVertices& out) {
  return transformVerticesImpl(draw, vp, first, last, out);
}

uint32_t clipSetupTriangles(const DrawCall& draw, const TransformedVertices& v, const Viewport& vp,
                            uint32_t first, uint32_t last, const TileGrid& grid,
                            ClipOutput& clipped, std::vector<TriangleSetup>& out, ChunkBins& bins,
                            ClipSetupCounts& counts) {
  return clipSetupTrianglesImpl(draw, v, vp, first, last, grid, clipped, out, bins, counts);
}

} // namespace raster::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <stdexcept>

namespace raster::detail {

Kernels kernels(Isa isa) {
  switch (isa) {
#if HWY_TARGETS & HWY_SCALAR
  case Isa::Scalar:
    return {&N_SCALAR::transformVertices, &N_SCALAR::clipSetupTriangles, &N_SCALAR::rasterizeBin,
            &N_SCALAR::rasterizeBinAnyState};
#endif
#if HWY_TARGETS & HWY_SSE4
  case Isa::Sse4:
    return {&N_SSE4::transformVertices, &N_SSE4::clipSetupTriangles, &N_SSE4::rasterizeBin,
            &N_SSE4::rasterizeBinAnyState};
#endif
#if HWY_TARGETS & HWY_AVX2
  case Isa::Avx2:
    return {&N_AVX2::transformVertices, &N_AVX2::clipSetupTriangles, &N_AVX2::rasterizeBin,
            &N_AVX2::rasterizeBinAnyState};
#endif
#if HWY_TARGETS & HWY_AVX3
  case Isa::Avx512:
    return {&N_AVX3::transformVertices, &N_AVX3::clipSetupTriangles, &N_AVX3::rasterizeBin,
            &N_AVX3::rasterizeBinAnyState};
#endif
  default:
    break;
  }
  throw std::invalid_argument("the rasteriser was not compiled for ISA " +
                              std::string(toString(isa)));
}

} // namespace raster::detail
#endif
