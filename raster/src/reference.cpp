#include <utility>

#include <raster/reference.h>

#include "stages.h"

namespace raster {

static_assert(kSubPixelsPerPixel == detail::kSubPixels, "the reference's grid is the pipeline's");

bool referenceCovers(const SnappedTriangle& tri, int i, int j) {
  SnappedTriangle t = tri;
  const int64_t area = (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) -
                       (t.x[2] - t.x[0]) * (t.y[1] - t.y[0]); // twice the signed area
  if (area == 0)
    return false; // degenerate: covers nothing
  if (area < 0) { // clockwise: swap two vertices, so that the inside is on the left
    std::swap(t.x[1], t.x[2]);
    std::swap(t.y[1], t.y[2]);
  }
  const int64_t px = kSubPixelsPerPixel * i + kSubPixelsPerPixel / 2; // the pixel centre
  const int64_t py = kSubPixelsPerPixel * j + kSubPixelsPerPixel / 2;
  for (int e = 0; e < 3; ++e) { // the edge from vertex e to vertex e + 1
    const int a = e, b = (e + 1) % 3;
    const int64_t dx = t.x[b] - t.x[a], dy = t.y[b] - t.y[a];
    const int64_t E = dx * (py - t.y[a]) - dy * (px - t.x[a]); // > 0: left of it, inside
    const bool topLeft = dy < 0 || (dy == 0 && dx < 0);        // y up, counter-clockwise
    if (E < 0 || (E == 0 && !topLeft))
      return false; // outside this edge, or on it and it is not top or left
  }
  return true;
}

std::vector<uint8_t> referenceCoverage(const SnappedTriangle& t, int width, int height) {
  std::vector<uint8_t> c(static_cast<size_t>(width) * height, 0);
  for (int j = 0; j < height; ++j) // every pixel of the target, no bounding box
    for (int i = 0; i < width; ++i)
      c[static_cast<size_t>(j) * width + i] = referenceCovers(t, i, j);
  return c;
}

} // namespace raster
