// resolve: from the block-swizzled framebuffer to linear images, rows bottom-up.
#include <raster/resolve.h>

namespace raster {
namespace {

template <class T, class Out, class Put>
std::vector<Out> resolve(const Framebuffer& fb, const T* data, size_t perPixel, Put put) {
  std::vector<Out> out(static_cast<size_t>(fb.width()) * fb.height() * perPixel);
  for (int y = 0; y < fb.height(); ++y) {
    const size_t row = static_cast<size_t>(y) * fb.width();
    for (int x = 0; x < fb.width(); ++x)
      put(&out[(row + x) * perPixel], data[fb.index(x, y)]);
  }
  return out;
}

} // namespace

std::vector<uint8_t> resolveColor(const Framebuffer& fb) {
  return resolve<uint32_t, uint8_t>(fb, fb.colorData(), 4, [](uint8_t* o, uint32_t c) {
    for (int k = 0; k < 4; ++k)
      o[k] = static_cast<uint8_t>(c >> (8 * k));
  });
}

std::vector<float> resolveDepth(const Framebuffer& fb) {
  return resolve<float, float>(fb, fb.depthData(), 1, [](float* o, float d) { *o = d; });
}

std::vector<uint32_t> resolvePrimitive(const Framebuffer& fb) {
  return resolve<uint32_t, uint32_t>(fb, fb.primData(), 1, [](uint32_t* o, uint32_t p) { *o = p; });
}

} // namespace raster
