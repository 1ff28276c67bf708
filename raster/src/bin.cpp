// bin: sort-middle. Each triangle goes to the tiles its bounding box touches, less
// the tiles that one of its edges rejects outright; order is submission order.
#include <algorithm>
#include <cassert>

#include "stages.h"

namespace raster::detail {

TileGrid makeTileGrid(int tileSize, int width, int height) {
  TileGrid grid;
  grid.tileSize = tileSize;
  grid.tilesX = (width + tileSize - 1) / tileSize;
  grid.tilesY = (height + tileSize - 1) / tileSize;
  grid.reciprocal = ((uint64_t(1) << 32) + tileSize - 1) / tileSize;
  return grid;
}

void binTriangleSpanning(const TriangleSetup& t, uint32_t index, const TileGrid& grid, int tx0,
                         int tx1, int ty0, int ty1, ChunkBins& bins) {
  const int ts = grid.tileSize;
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx) {
      // The pixel centres of the tile within the bounding box: reject the tile if
      // an edge function is negative at the corner where it is largest.
      const int x0 = std::max(tx * ts, int(t.minX)), x1 = std::min(tx * ts + ts - 1, int(t.maxX));
      const int y0 = std::max(ty * ts, int(t.minY)), y1 = std::min(ty * ts + ts - 1, int(t.maxY));
      bool rejected = false;
      for (int e = 0; e < 3 && !rejected; ++e) {
        const int64_t fx = t.A[e] > 0 ? x1 : x0, fy = t.B[e] > 0 ? y1 : y0;
        rejected = int64_t(t.A[e]) * fx + int64_t(t.B[e]) * fy + t.K[e] < 0;
      }
      if (!rejected)
        bins.add(static_cast<size_t>(ty) * grid.tilesX + tx, index);
    }
}

void ChunkBins::sortByTile() {
  assert(!first.empty() && "ChunkBins: reset before binning");
  const size_t tiles = first.size() - 1;
  for (size_t t = 0; t < tiles; ++t)
    first[t + 1] += first[t];
  cursor.assign(first.begin(), first.end() - 1);
  items.resize(pairs.size());
  for (const uint64_t p : pairs)
    items[cursor[p >> 32]++] = static_cast<uint32_t>(p);
}

} // namespace raster::detail
