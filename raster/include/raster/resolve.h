// resolve: the framebuffer as linear images, rows top-down (as image files are).
#pragma once

#include <cstdint>
#include <vector>

#include <raster/framebuffer.h>

namespace raster {

// width * height * 4 bytes, RGBA, first row = top of the image.
std::vector<uint8_t> resolveColor(const Framebuffer& fb);
// width * height window depths, first row = top.
std::vector<float> resolveDepth(const Framebuffer& fb);
// width * height primitive ids, first row = top.
std::vector<uint32_t> resolvePrimitive(const Framebuffer& fb);

} // namespace raster
