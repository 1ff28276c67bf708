// resolve: the framebuffer as linear images, row by row from the bottom (GL window
// coordinates, as the framebuffer; scene/image_io.h flips them once for image files).
#pragma once

#include <cstdint>
#include <vector>

#include <raster/framebuffer.h>

namespace raster {

// width * height * 4 bytes, RGBA, first row = bottom of the image.
std::vector<uint8_t> resolveColor(const Framebuffer& fb);
// width * height window depths, first row = bottom.
std::vector<float> resolveDepth(const Framebuffer& fb);
// width * height primitive ids, first row = bottom.
std::vector<uint32_t> resolvePrimitive(const Framebuffer& fb);

} // namespace raster
