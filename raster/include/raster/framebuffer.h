// The render target: RGBA8 colour, float window depth, uint32 primitive id.
//
// Conventions (docs/conventions.md): GL window coordinates, origin at the bottom-left
// corner, x right, y up; pixel (x, y) covers [x, x+1] x [y, y+1] and is sampled at its
// centre (x + 0.5, y + 0.5). Depth is window depth in [0, 1] (1 = far), cleared to 1.
// The primitive id of a pixel is the index, in its draw call's index list divided by 3
// plus the draw's primitiveBase, of the triangle that wrote it; kNoPrimitive where none did.
//
// Storage is internal: pixels are kept in 8 x 8 blocks, each block's 64 pixels
// contiguous (row-major inside the block), blocks row-major. Use the accessors, or
// resolve.h for linear, top-down images.
//
// The framebuffer remembers which blocks hold the last clear's values with nothing written
// since, so that a frame that clears to the same values skips them (docs/raster.md, "Clean
// blocks"). The non-const data accessors hand out the pixels for writing: they make it forget,
// and the next clear writes every block again. So a pointer they return is for writing only
// until the next clear or draw of this framebuffer: ask for it again after each.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace raster {

inline constexpr uint32_t kNoPrimitive = 0xFFFFFFFFu;
// Largest width or height of a target. The fixed-point edge functions are proven not
// to overflow up to this size (docs/raster.md, "Fixed point").
inline constexpr int kMaxTargetSize = 8192;
inline constexpr int kBlockSize = 8;
inline constexpr int kBlockPixels = kBlockSize * kBlockSize;

// RGBA8 packed as r | g << 8 | b << 16 | a << 24.
inline constexpr uint32_t packRgba8(uint32_t r, uint32_t g, uint32_t b, uint32_t a) {
  return r | (g << 8) | (b << 16) | (a << 24);
}

namespace detail {

// Storage aligned to a cache line (64 bytes), for the pixel arrays: each block's 256 bytes of
// colour, depth or ids then fill four whole lines, a vector of 16 pixels is one line, and no line
// holds pixels of two blocks, which two tiles drawn on two threads at once could both write.
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlignment{64};
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) noexcept {}
  T* allocate(size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlignment)); }
  void deallocate(T* p, size_t) noexcept { ::operator delete(p, kAlignment); }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const noexcept {
    return true;
  }
};

struct FramebufferAccess;

} // namespace detail

class Framebuffer {
public:
  // Throws std::invalid_argument unless 1 <= width, height <= kMaxTargetSize.
  Framebuffer(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  int blocksX() const { return blocksX_; }
  int blocksY() const { return blocksY_; }

  void clear(uint32_t rgba = packRgba8(0, 0, 0, 255), float depth = 1.0f);

  uint32_t color(int x, int y) const { return color_[index(x, y)]; }
  float depth(int x, int y) const { return depth_[index(x, y)]; }
  uint32_t primitive(int x, int y) const { return prim_[index(x, y)]; }

  // Offset of pixel (x, y) in the internal arrays.
  size_t index(int x, int y) const {
    const size_t block = static_cast<size_t>(y / kBlockSize) * blocksX_ + x / kBlockSize;
    return block * kBlockPixels + (y % kBlockSize) * kBlockSize + (x % kBlockSize);
  }
  // The first pixel of block (bx, by) in the internal arrays.
  size_t blockOffset(int bx, int by) const {
    return (static_cast<size_t>(by) * blocksX_ + bx) * kBlockPixels;
  }

  // For writing: the framebuffer forgets which blocks are clean (above).
  uint32_t* colorData() {
    cleanKnown_ = false;
    return color_.data();
  }
  float* depthData() {
    cleanKnown_ = false;
    return depth_.data();
  }
  uint32_t* primData() {
    cleanKnown_ = false;
    return prim_.data();
  }
  const uint32_t* colorData() const { return color_.data(); }
  const float* depthData() const { return depth_.data(); }
  const uint32_t* primData() const { return prim_.data(); }

private:
  friend struct detail::FramebufferAccess;
  int width_, height_, blocksX_, blocksY_;
  std::vector<uint32_t, detail::CacheLineAllocator<uint32_t>> color_;
  std::vector<float, detail::CacheLineAllocator<float>> depth_;
  std::vector<uint32_t, detail::CacheLineAllocator<uint32_t>> prim_;
  // While cleanKnown_, clean_[b] != 0 says block b holds colour cleanRgba_, depth cleanDepth_
  // and kNoPrimitive in every pixel, written by nothing since.
  std::vector<uint8_t> clean_;
  uint32_t cleanRgba_ = 0;
  float cleanDepth_ = 0.0f;
  bool cleanKnown_ = false;
};

namespace detail {

// The rasteriser's own access: the pixels for writing, and the blocks known clean, which it
// keeps up to date as it clears and draws (pipeline.cpp).
struct FramebufferAccess {
  static uint32_t* color(Framebuffer& fb) { return fb.color_.data(); }
  static float* depth(Framebuffer& fb) { return fb.depth_.data(); }
  static uint32_t* prim(Framebuffer& fb) { return fb.prim_.data(); }
  static uint8_t* clean(Framebuffer& fb) { return fb.clean_.data(); }
  // Whether the blocks marked clean hold exactly these values.
  static bool cleanAs(const Framebuffer& fb, uint32_t rgba, float depth);
  // No block is known clean until the next setClean.
  static void forget(Framebuffer& fb) { fb.cleanKnown_ = false; }
  // From now on the blocks marked clean hold these values.
  static void setClean(Framebuffer& fb, uint32_t rgba, float depth) {
    fb.cleanRgba_ = rgba;
    fb.cleanDepth_ = depth;
    fb.cleanKnown_ = true;
  }
  // Every block holds these values now (a whole clear): all marked clean to them.
  static void setAllClean(Framebuffer& fb, uint32_t rgba, float depth) {
    std::fill(fb.clean_.begin(), fb.clean_.end(), uint8_t(1));
    setClean(fb, rgba, depth);
  }
};

} // namespace detail

} // namespace raster
