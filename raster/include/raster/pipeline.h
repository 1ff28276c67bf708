// The rasteriser: vertex -> clip -> setup -> bin -> rasterise -> depth -> shade -> resolve.
//
//   Rasterizer r({.isa = Isa::Avx2, .threads = 2});
//   Framebuffer fb(1024, 768);
//   fb.clear();
//   FrameStats s = r.draw(fb, draws);
//
// Output (colour, depth, primitive id) is bit-identical for every Isa, thread count and
// tile size. Conventions: framebuffer.h and draw.h; the stages: docs/raster.md.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>

#include <raster/draw.h>
#include <raster/framebuffer.h>
#include <raster/isa.h>

namespace raster {

// What a frame starts from: colour (packRgba8) and window depth.
struct ClearValues {
  uint32_t rgba = packRgba8(0, 0, 0, 255);
  float depth = 1.0f;
};

// Most threads a Rasterizer runs (a bound on what a caller may ask for).
inline constexpr int kMaxThreads = 256;

// The tile size RasterOptions::tileSize = 0 chooses for a target of width x height pixels drawn
// on `threads` threads: 128 pixels when that still makes at least kTilesPerThread tiles a thread,
// else 64. Larger tiles cost less (fewer triangles over two tiles, fewer bins), smaller ones
// share the frame out among more cores (docs/benchmarks.md, the seventh sitting).
inline constexpr int kTilesPerThread = 16;
int autoTileSize(int width, int height, int threads);

struct RasterOptions {
  Isa isa = bestIsa();
  int threads = 0;  // 0: all hardware threads; at most kMaxThreads
  int tileSize = 0; // pixels, a multiple of 8 in [8, 256]; 0: autoTileSize per frame
  // Times every task of each stage's parallel loop (FrameStats::profile), for the
  // benchmark's projection to more cores (rtb bench --amdahl); off, nothing is timed inside.
  bool profile = false;
};

// Milliseconds per stage. Clip, setup and bin run together, chunk by chunk, each triangle
// set up as it leaves the clipper and binned as it is set up (docs/raster.md), and are
// timed together.
struct StageTimes {
  double vertex = 0, clipSetupBin = 0, rasterize = 0;
  double total() const { return vertex + clipSetupBin + rasterize; }
};

// What one stage's parallel loop did (RasterOptions::profile): its tasks (chunks of
// vertices or triangles, or tiles: their number fixed by the frame, not the threads), their
// summed and largest time, the loop's wall time, and the stage's time outside the loop (the
// serial part: lists of chunks, buffers sized, counts summed).
struct StageProfile {
  size_t tasks = 0;
  double taskSumMs = 0, taskMaxMs = 0, loopMs = 0, serialMs = 0;
};

struct FrameStats {
  Isa isa = Isa::Scalar;
  int threads = 1;
  int tileSize = 0;          // pixels, the frame's (RasterOptions::tileSize or autoTileSize)
  uint64_t submitted = 0;    // triangles in the draw calls
  uint64_t afterClip = 0;    // triangles out of the clipper (rejected ones gone, clipped
                             // polygons split into triangles)
  uint64_t afterCull = 0;    // of those, not back-face culled and not of zero area
  uint64_t clipped = 0;      // submitted triangles that needed real clipping
  uint64_t pixelsShaded = 0; // fragments that passed the depth test
  // 8 x 8 blocks the frame's clear wrote: those already holding its values, written by nothing
  // since, are skipped (docs/raster.md, "Clean blocks").
  uint64_t blocksCleared = 0;
  StageTimes ms;
  // vertex, clip + setup + bin, rasterise; set only with RasterOptions::profile.
  std::array<StageProfile, 3> profile{};
};

// Threads: a Rasterizer runs each draw in a tbb::task_arena of its own, of
// options().threads threads; it changes none of TBB's process-wide settings. Running more
// threads than the machine has cores needs tbb::global_control::max_allowed_parallelism
// set by the caller (the tests and rtb do). One draw() or clear() at a time per
// Rasterizer: it keeps its per-frame buffers between frames (checked by an assertion in
// debug builds). Different Rasterizers may draw at the same time from different threads,
// each into its own Framebuffer; DrawCalls and Textures are only read, and may be shared.
class Rasterizer {
public:
  // Throws std::invalid_argument for an Isa this CPU lacks, threads outside
  // [0, kMaxThreads] or a bad tile size.
  explicit Rasterizer(RasterOptions options = {});
  ~Rasterizer();
  Rasterizer(Rasterizer&&) noexcept;
  Rasterizer& operator=(Rasterizer&&) noexcept;

  const RasterOptions& options() const { return options_; }

  // Draws the calls in order into fb. Throws std::invalid_argument for malformed draw
  // calls (index out of range, attribute arrays of the wrong size, a Textured draw
  // without a texture), before anything is drawn or cleared. The caller guarantees
  // (asserted): no other draw() or clear() of this Rasterizer is running, and neither fb
  // nor any DrawCall's arrays change until it returns.
  FrameStats draw(Framebuffer& fb, std::span<const DrawCall> draws);
  // The same after clearing fb to `clearFirst`: the result of clear() then draw(), but
  // each tile is cleared by the thread that draws it, just before, while its pixels are
  // in that core's cache (the clear's time is then part of ms.rasterize), and only its blocks
  // that do not still hold these values from the last clear (Framebuffer, "clean blocks").
  FrameStats draw(Framebuffer& fb, std::span<const DrawCall> draws, const ClearValues& clearFirst);

  // Framebuffer::clear with the rasteriser's threads (rows of blocks in parallel): the
  // same result.
  void clear(Framebuffer& fb, uint32_t rgba = packRgba8(0, 0, 0, 255), float depth = 1.0f);

private:
  FrameStats drawImpl(Framebuffer& fb, std::span<const DrawCall> draws, const ClearValues* clear);
  RasterOptions options_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace raster
