#include <algorithm>
#include <stdexcept>
#include <string>

#include <raster/draw.h>
#include <raster/framebuffer.h>

namespace raster {
namespace {

bool powerOfTwo(int v) {
  return v > 0 && (v & (v - 1)) == 0;
}

} // namespace

Texture Texture::fromRgba8(int width, int height, std::vector<uint32_t> texels, bool mipmapped) {
  if (!powerOfTwo(width) || !powerOfTwo(height))
    throw std::invalid_argument("texture sizes must be powers of two (got " +
                                std::to_string(width) + "x" + std::to_string(height) + ")");
  if (texels.size() != static_cast<size_t>(width) * height)
    throw std::invalid_argument("texture has the wrong number of texels");
  Texture t;
  t.mipmapped = mipmapped;
  t.levels.push_back({width, height, std::move(texels)});
  while (mipmapped && (t.levels.back().width > 1 || t.levels.back().height > 1)) {
    const Level& src = t.levels.back();
    Level dst;
    dst.width = std::max(1, src.width / 2);
    dst.height = std::max(1, src.height / 2);
    dst.texels.resize(static_cast<size_t>(dst.width) * dst.height);
    for (int y = 0; y < dst.height; ++y)
      for (int x = 0; x < dst.width; ++x) {
        uint32_t sum[4] = {0, 0, 0, 0};
        for (int dy = 0; dy < 2; ++dy)
          for (int dx = 0; dx < 2; ++dx) {
            const int sx = std::min(2 * x + dx, src.width - 1);
            const int sy = std::min(2 * y + dy, src.height - 1);
            const uint32_t c = src.texels[static_cast<size_t>(sy) * src.width + sx];
            for (int k = 0; k < 4; ++k)
              sum[k] += (c >> (8 * k)) & 0xFF;
          }
        dst.texels[static_cast<size_t>(y) * dst.width + x] =
            packRgba8((sum[0] + 2) / 4, (sum[1] + 2) / 4, (sum[2] + 2) / 4, (sum[3] + 2) / 4);
      }
    t.levels.push_back(std::move(dst));
  }
  for (const Level& level : t.levels) {
    t.levelOffsets.push_back(static_cast<int32_t>(t.packed.size()));
    t.packed.insert(t.packed.end(), level.texels.begin(), level.texels.end());
  }
  return t;
}

glm::dvec4 specifyClipPlane(const glm::dvec4& plane, const glm::dmat4& modelview) {
  // Row vector times matrix: (plane * M^-1)_j = sum_i plane_i (M^-1)_ij.
  return plane * glm::inverse(modelview);
}

} // namespace raster
