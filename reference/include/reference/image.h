// The frame every renderer produces, so that any two can be compared pixel by pixel:
// colour, window depth and primitive id, in GL window coordinates (row 0 at the bottom,
// pixel centres at +0.5).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <raster/draw.h>
#include <raster/framebuffer.h>
#include <raster/pipeline.h>
#include <scene/frame.h>

namespace reference {

struct Image {
  int width = 0, height = 0;
  std::vector<uint32_t> color; // packRgba8; black (alpha 255) where nothing was drawn
  std::vector<float> depth;    // window depth in [0, 1]; 1 where nothing wrote depth
  std::vector<uint32_t> prim;  // primitive id; raster::kNoPrimitive where nothing was drawn
  std::string renderer;        // what made it ("ours avx512 2 threads", "llvmpipe (LLVM 15...)")

  Image() = default;
  Image(int w, int h);
  size_t index(int x, int y) const { return static_cast<size_t>(y) * width + x; }
  // Rows top-down, RGBA bytes: for image files.
  std::vector<uint8_t> rgbaTopDown() const;
};

// Our rasteriser's image of the frame.
Image renderOurs(const scene::FrameSpec& frame, const raster::RasterOptions& options = {},
                 raster::FrameStats* stats = nullptr);
// Our rasteriser's image of the given draw calls (scene::drawCalls(frame), or altered
// ones: the independence test draws a wrong matrix or plane this way).
Image renderOurs(const scene::FrameSpec& frame, std::span<const raster::DrawCall> draws,
                 const raster::RasterOptions& options = {}, raster::FrameStats* stats = nullptr);

} // namespace reference
