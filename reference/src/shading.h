// The frame's shading, written again in double for the ray caster: the definitions of
// docs/raster.md (Lambert, GL's MIPMAP_NEAREST level choice, nearest or bilinear texels),
// not the rasteriser's code.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

#include <raster/draw.h>
#include <raster/framebuffer.h>

namespace reference::detail {

inline double lambert(const glm::dvec3& n, const glm::dvec3& light, double ambient) {
  const double len2 = glm::dot(n, n);
  const double cosine = len2 > 0 ? glm::dot(n, light) / std::sqrt(len2) : 0.0;
  return ambient + (1.0 - ambient) * std::max(cosine, 0.0);
}

inline glm::dvec4 texel(const raster::Texture::Level& l, int x, int y, raster::TextureWrap wrap) {
  if (wrap == raster::TextureWrap::Repeat) {
    x &= l.width - 1, y &= l.height - 1;
  } else {
    x = std::clamp(x, 0, l.width - 1), y = std::clamp(y, 0, l.height - 1);
  }
  const uint32_t t = l.texels[static_cast<size_t>(y) * l.width + x];
  return glm::dvec4(t & 0xFF, (t >> 8) & 0xFF, (t >> 16) & 0xFF, t >> 24);
}

// The texture at (u, v), in 0..255, for a pixel footprint rho^2 (texels of level 0 per
// pixel, squared, the larger of the two screen axes).
inline glm::dvec4 sample(const raster::Texture& tex, double u, double v, double rho2) {
  int level = 0;
  const int levels = tex.mipmapped ? static_cast<int>(tex.levels.size()) : 1;
  while (level + 1 < levels && rho2 > std::ldexp(1.0, 2 * level + 1))
    ++level;
  const raster::Texture::Level& l = tex.levels[level];
  const double su = u * l.width, sv = v * l.height;
  if (tex.filter == raster::TextureFilter::Nearest)
    return texel(l, static_cast<int>(std::floor(su)), static_cast<int>(std::floor(sv)), tex.wrap);
  const double x = su - 0.5, y = sv - 0.5;
  const double fx0 = std::floor(x), fy0 = std::floor(y);
  const double fx = x - fx0, fy = y - fy0;
  const int x0 = static_cast<int>(fx0), y0 = static_cast<int>(fy0);
  const glm::dvec4 bottom =
      texel(l, x0, y0, tex.wrap) * (1 - fx) + texel(l, x0 + 1, y0, tex.wrap) * fx;
  const glm::dvec4 top =
      texel(l, x0, y0 + 1, tex.wrap) * (1 - fx) + texel(l, x0 + 1, y0 + 1, tex.wrap) * fx;
  return bottom * (1 - fy) + top * fy;
}

// RGBA in 0..255 rounded to nearest and packed.
inline uint32_t pack(const glm::dvec4& c) {
  auto ch = [](double x) {
    return static_cast<uint32_t>(std::floor(std::clamp(x, 0.0, 255.0) + 0.5));
  };
  return raster::packRgba8(ch(c.r), ch(c.g), ch(c.b), ch(c.a));
}

} // namespace reference::detail
