// SIMD instruction sets the rasteriser's kernels are compiled for (one Highway source,
// compiled once per target), and the choice among them at run time.
//
// scalar  Highway's HWY_SCALAR target: one lane, plain C++ arithmetic; the reference.
// sse4    SSE4.2, 4 float lanes.   avx2  AVX2, 8 lanes.   avx512  AVX-512 (F/BW/DQ/VL), 16 lanes.
// Every target gives bit-identical output (tests/raster/isa_test.cpp). The scalar target
// skips the one-pass path for small triangles (rasterize-inl.h: it needs a lane group of
// at least 4 pixels) and draws them by the block path, which computes the same integers
// and floating-point operations: the output is the same, only slower.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

namespace raster {

enum class Isa { Scalar, Sse4, Avx2, Avx512 };

std::string_view toString(Isa isa);
// Parses "scalar", "sse4", "avx2", "avx512"; "best" gives bestIsa().
std::optional<Isa> parseIsa(std::string_view name);
// Whether this CPU can run the target.
bool isaSupported(Isa isa);
// The targets this CPU runs, scalar first.
std::vector<Isa> supportedIsas();
// The widest target this CPU runs.
Isa bestIsa();
// Lanes of 32-bit floats per vector on the target.
int isaLanes(Isa isa);

} // namespace raster
