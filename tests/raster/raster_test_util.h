// Shared by the rasteriser tests: triangles in window coordinates, rendering helpers,
// and a plain int64 reference rasteriser.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <glm/glm.hpp>

#include <raster/pipeline.h>
#include <raster/reference.h>

namespace rtest {

using namespace raster;

inline constexpr int kSub = 256; // sub-pixels per pixel

// Maps window coordinates (pixels, origin bottom-left) and NDC depth z to clip space
// with w = 1: what a test needs to place vertices exactly on the sub-pixel grid.
inline glm::dmat4 clipFromWindow(int width, int height) {
  glm::dmat4 m(1.0);
  m[0][0] = 2.0 / width;
  m[1][1] = 2.0 / height;
  m[3][0] = -1.0;
  m[3][1] = -1.0;
  return m;
}

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec4> colors;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;
  std::vector<uint32_t> indices;

  void triangle(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const uint32_t base = static_cast<uint32_t>(positions.size());
    positions.insert(positions.end(), {a, b, c});
    indices.insert(indices.end(), {base, base + 1, base + 2});
  }
  DrawCall draw(const glm::dmat4& clipFromObject, DrawState state = noDepth()) const {
    DrawCall d;
    d.positions = positions;
    d.colors = colors;
    d.normals = normals;
    d.uvs = uvs;
    d.indices = indices;
    d.clipFromObject = clipFromObject;
    d.state = state;
    return d;
  }
  static DrawState noDepth() {
    DrawState s;
    s.depthTest = false;
    return s;
  }
};

// A sub-pixel grid point as a window-space position.
inline glm::vec3 sub(int64_t X, int64_t Y, float z = 0.0f) {
  return glm::vec3(static_cast<float>(X) / kSub, static_cast<float>(Y) / kSub, z);
}

struct Render {
  Framebuffer fb;
  FrameStats stats;
};

inline Render render(int width, int height, const std::vector<DrawCall>& draws,
                     RasterOptions options = {.isa = Isa::Scalar, .threads = 1}) {
  Render r{Framebuffer(width, height), {}};
  r.fb.clear();
  Rasterizer rasterizer(options);
  r.stats = rasterizer.draw(r.fb, draws);
  return r;
}

// Pixels (x, y) with a primitive, as a bitmap in row-major bottom-up order.
inline std::vector<uint8_t> coverage(const Framebuffer& fb) {
  std::vector<uint8_t> c(static_cast<size_t>(fb.width()) * fb.height());
  for (int y = 0; y < fb.height(); ++y)
    for (int x = 0; x < fb.width(); ++x)
      c[static_cast<size_t>(y) * fb.width() + x] = fb.primitive(x, y) != kNoPrimitive;
  return c;
}

// How many of the triangles of `mesh` (each drawn alone) cover each pixel.
inline std::vector<int> countBuffer(int width, int height, const Mesh& mesh,
                                    const glm::dmat4& clipFromObject, bool cull = false) {
  std::vector<int> count(static_cast<size_t>(width) * height, 0);
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    Mesh one;
    for (int k = 0; k < 3; ++k)
      one.positions.push_back(mesh.positions[mesh.indices[t + k]]);
    one.indices = {0, 1, 2};
    DrawState s = Mesh::noDepth();
    s.cullBackFaces = cull;
    const Render r = render(width, height, {one.draw(clipFromObject, s)});
    const auto c = coverage(r.fb);
    for (size_t i = 0; i < c.size(); ++i)
      count[i] += c[i];
  }
  return count;
}

// The reference rasteriser (raster/reference.h), under the tests' names.
using RefTriangle = SnappedTriangle;
inline bool refCovers(const RefTriangle& t, int i, int j) {
  return referenceCovers(t, i, j);
}

} // namespace rtest
