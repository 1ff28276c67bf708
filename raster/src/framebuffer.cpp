#include <algorithm>
#include <bit>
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
  clean_.resize(static_cast<size_t>(blocksX_) * blocksY_);
  clear();
}

void Framebuffer::clear(uint32_t rgba, float depth) {
  std::fill(color_.begin(), color_.end(), rgba);
  std::fill(depth_.begin(), depth_.end(), depth);
  std::fill(prim_.begin(), prim_.end(), kNoPrimitive);
  detail::FramebufferAccess::setAllClean(*this, rgba, depth);
}

namespace detail {

bool FramebufferAccess::cleanAs(const Framebuffer& fb, uint32_t rgba, float depth) {
  // Bit for bit: a depth of -0 is not a clear to +0, and a NaN clear is a clear to that NaN.
  return fb.cleanKnown_ && fb.cleanRgba_ == rgba &&
         std::bit_cast<uint32_t>(fb.cleanDepth_) == std::bit_cast<uint32_t>(depth);
}

} // namespace detail

} // namespace raster
