// The frame every renderer produces, so that any two can be compared pixel by pixel:
// colour, window depth and primitive id, in GL window coordinates (row 0 at the bottom,
// pixel centres at +0.5).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <projection/projector.h>
#include <projection/viewing.h>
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
  // RGBA bytes, rows bottom-up as the image (scene/image_io.h writes them).
  std::vector<uint8_t> rgba() const;
};

// Our rasteriser's image of the frame.
Image renderOurs(const scene::FrameSpec& frame, const raster::RasterOptions& options = {},
                 raster::FrameStats* stats = nullptr);
// Our rasteriser's image of the given draw calls (scene::drawCalls(frame), or altered
// ones: the independence test draws a wrong matrix or plane this way).
Image renderOurs(const scene::FrameSpec& frame, std::span<const raster::DrawCall> draws,
                 const raster::RasterOptions& options = {}, raster::FrameStats* stats = nullptr);

// How two images of the same size differ, channel by channel (red, green, blue).
struct ImageDifference {
  double mean = 0.0;     // mean absolute difference per channel, 0..255
  double fraction = 0.0; // of the pixels, those where a channel differs by more than kOff
  Image map;             // the difference, brightened 4 x
  static constexpr int kOff = 24;
};
ImageDifference difference(const Image& a, const Image& b);

// Image quality of `b` against the reference `a` (the same size) over the pixels where
// `mask` is not 0 (one byte per pixel). PSNR: red, green and blue, peak 255, in dB;
// +infinity where they are equal there. SSIM: Wang et al. 2004 on the luma (Rec. 601
// weights of the 8-bit values), Gaussian window sigma 1.5 (11 x 11), C1 = (0.01 255)^2,
// C2 = (0.03 255)^2, the window clipped to the image; the mean of the SSIM map over the
// mask. Both 0 pixels in the mask: NaN.
double psnr(const Image& a, const Image& b, const std::vector<uint8_t>& mask);
double ssim(const Image& a, const Image& b, const std::vector<uint8_t>& mask);

// The projector frame thrown onto the window by the physical projector p, sampled at the
// centres of a width x height grid over the window (scene::simulateWindow, channel by
// channel): what a camera at the eye sees of the table (window NDC is what the eye sees,
// the orthoscopic property).
Image tableImage(const Image& frame, const projection::Viewing& v,
                 const projection::ProjectorModel& p, int width, int height);

} // namespace reference
