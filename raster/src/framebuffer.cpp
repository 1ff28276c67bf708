#include <algorithm>
#include <stdexcept>
#include <string>

#include <raster/framebuffer.h>

namespace raster {

Framebuffer::Framebuffer(int width, int height) : width_(width), height_(height) {
  if (width < 1 || height < 1 || width > kMaxTargetSize || height > kMaxTargetSize)
    throw std::invalid_argument("render target " + std::to_string(width) + "x" +
                                std::to_string(height) + " is outside 1x1 .. " +
                                std::to_string(kMaxTargetSize) + "x" +
                                std::to_string(kMaxTargetSize));
  blocksX_ = (width + kBlockSize - 1) / kBlockSize;
  blocksY_ = (height + kBlockSize - 1) / kBlockSize;
  const size_t n = static_cast<size_t>(blocksX_) * blocksY_ * kBlockPixels;
  color_.resize(n);
  depth_.resize(n);
  prim_.resize(n);
  clear();
}

void Framebuffer::clear(uint32_t rgba, float depth) {
  std::fill(color_.begin(), color_.end(), rgba);
  std::fill(depth_.begin(), depth_.end(), depth);
  std::fill(prim_.begin(), prim_.end(), kNoPrimitive);
}

} // namespace raster
