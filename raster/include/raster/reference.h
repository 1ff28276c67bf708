// The reference rasteriser: which pixels a triangle covers, written to be read, not to be
// fast. It is what the pipeline's coverage must equal bit for bit (tests/raster, the raster
// fuzzer), and the fill rule of docs/conventions.md in a dozen lines.
//
// Conventions: vertices on the sub-pixel grid, kSubPixelsPerPixel (256) steps a pixel, in window
// coordinates (origin at the bottom-left corner, y up); pixel (i, j) has its centre at
// (256 i + 128, 256 j + 128); either winding; every product in 64-bit integers, so nothing
// rounds and nothing overflows for coordinates within +-2^30.
#pragma once

#include <cstdint>
#include <vector>

namespace raster {

// Sub-pixel steps a pixel (8 bits, as the pipeline: checked where it is compiled).
inline constexpr int64_t kSubPixelsPerPixel = 256;

struct SnappedTriangle {
  int64_t x[3], y[3]; // sub-pixels
};

// Whether the triangle covers pixel (i, j): its centre strictly inside every edge, or on
// an edge that is a top or a left edge (the top-left rule: shared edges covered once).
bool referenceCovers(const SnappedTriangle& t, int i, int j);

// The coverage of a width x height target, one byte a pixel (1: covered), rows bottom-up.
std::vector<uint8_t> referenceCoverage(const SnappedTriangle& t, int width, int height);

} // namespace raster
