// Internal: the data that flows between the pipeline stages, and the stage functions.
// One file per stage: vertex.cpp, clip.cpp, setup.cpp, bin.cpp, rasterize-inl.h,
// depth-inl.h, shade-inl.h (the last three compiled per SIMD target by kernels.cpp),
// resolve.cpp; pipeline.cpp runs them.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <glm/glm.hpp>
#include <hwy/cache_control.h>

#include <raster/draw.h>
#include <raster/framebuffer.h>
#include <raster/isa.h>

namespace raster::detail {

// Clip-space planes every triangle is clipped against, then the user planes.
enum ClipPlaneBit : uint32_t {
  kGuardLeft = 1u << 0,   // x >= -g w
  kGuardRight = 1u << 1,  // x <= g w
  kGuardBottom = 1u << 2, // y >= -g w
  kGuardTop = 1u << 3,    // y <= g w
  kNear = 1u << 4,        // z >= -w
  kFar = 1u << 5,         // z <= w
  kPositiveW = 1u << 6,   // w >= kMinW
  kFirstUserPlane = 7,    // user plane i is bit kFirstUserPlane + i
  kNotFinite = 1u << 31,  // a coordinate is NaN or infinite: the triangle is dropped
};
inline constexpr int kFixedPlanes = 7;
inline constexpr int kAllPlanes = kFixedPlanes + kMaxClipPlanes;
// Smallest clip w kept: vertices nearer the eye plane than this are clipped away, so
// that the perspective divide never meets 0, a denormal or a negative w.
inline constexpr float kMinW = 1.0f / (1 << 30);
// Guard band, in pixels beyond each edge of the target. Window coordinates then stay
// within +-(kMaxTargetSize + kGuardPixels) < 2^15 pixels = 2^23 sub-pixels (raster.md).
inline constexpr int kGuardPixels = 8192;
inline constexpr int kSubPixelBits = 8;
// 1.5 * 2^52: a double integer x with |x| < 2^51 added to it is exactly the sum's low mantissa
// bits, and (x + kRoundShift) - kRoundShift rounds any |x| <= 2^51 to the nearest integer, ties to
// even (the snap to sub-pixels, and setup's conversion of its edge offsets to int64).
inline constexpr double kRoundShift = 6755399441055744.0;
inline constexpr int kSubPixels = 1 << kSubPixelBits;

// A vertex after the perspective divide and the viewport transform: window position
// snapped to the sub-pixel grid, window depth and 1/w. Computed once per vertex for
// the vertices no plane clips, and for each vertex the clipper makes.
struct WindowVertex {
  glm::i32vec2 XY; // sub-pixels, |X|, |Y| <= 2^23
  double z;        // window depth
  double invW;     // 1 / w
};

// A vertex's window position, depth and 1 / w, together: setup reads all three for a triangle it
// keeps, from one record rather than two arrays (a million triangles, whose vertices do not stay in
// cache, drew 1.7 % faster so, 2.7 % culled; docs/benchmarks.md, the seventh sitting).
struct ProjectedVertex {
  glm::i32vec2 XY; // sub-pixels, |X|, |Y| <= 2^23
  double z;        // window depth
  double invW;     // 1 / w
};
static_assert(sizeof(ProjectedVertex) == 24 && offsetof(ProjectedVertex, z) == 8);

// The user planes whose distances the vertex stage keeps, and the clipper reads: those up to the
// draw's last enabled one (a disabled plane among them has distance 0).
inline int userPlaneCount(uint32_t clipPlaneMask) {
  return std::bit_width(clipPlaneMask & ((1u << kMaxClipPlanes) - 1));
}

// vertex: per draw, clip-space positions, user-plane distances, outcodes, and the
// window vertices of those inside every plane.
struct TransformedVertices {
  std::vector<glm::vec4> clip;
  // Plane-major: plane i of vertex v at i * (vertex count) + v, for the userPlaneCount planes;
  // empty without user planes.
  std::vector<float> planeDistances;
  // Apart from the rest: the trivial tests read only the outcodes.
  std::vector<uint32_t> outcodes;         // bit set: outside that plane
  std::vector<ProjectedVertex> projected; // valid where outcodes == 0
  // The OR of every vertex's outcode: 0 when each is inside every plane, so that no triangle of
  // the draw needs its outcodes read (setup-inl.h). All ones where it is not known.
  uint32_t outcodesOr = ~0u;
};

// Guard-band factors: |x| <= guardX * w keeps window x within the guard band.
struct Viewport {
  int width = 0, height = 0;
  float guardX = 1.0f, guardY = 1.0f;
};
Viewport makeViewport(int width, int height);

// Transforms vertices [first, last) of the draw; out is sized for all of them. One
// Highway kernel per SIMD target (vertex-inl.h), all bit-identical to toWindow. Returns the OR of
// the outcodes it wrote (for TransformedVertices::outcodesOr).
using TransformVerticesFn = uint32_t (*)(const DrawCall& draw, const Viewport& vp, size_t first,
                                         size_t last, TransformedVertices& out);

// The perspective divide, viewport transform and snap of one clip-space vertex.
WindowVertex toWindow(const glm::vec4& clip, const Viewport& vp);

// clip: triangles ready for setup, in submission order. A triangle inside every plane
// is passed on by reference (clipped = kUnclipped); a clipped one becomes a fan of
// ClippedTriangles, whose bary[k] are the barycentric coordinates of vertex k in the
// submitted triangle (its provenance), so attributes stay exact.
inline constexpr uint32_t kUnclipped = 0xFFFFFFFFu;
// The provenance of an unclipped triangle's vertices: the corners themselves.
inline const glm::vec3 kCornerBary[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
struct TriangleRef {
  uint32_t triangle; // index of the submitted triangle in its draw
  uint32_t clipped;  // index into ClipOutput::clipped, or kUnclipped
};
struct ClippedTriangle {
  WindowVertex v[3];
  glm::vec3 bary[3];
};
struct ClipOutput {
  uint32_t draw = 0;
  std::vector<TriangleRef> refs;
  std::vector<ClippedTriangle> clipped;
  uint64_t needClipping = 0; // submitted triangles that needed real clipping
  void clear() {
    refs.clear();
    clipped.clear();
    needClipping = 0;
  }
};

// Clips the triangles [first, last) of the draw into out: the plain statement of the stage,
// which the pipeline runs fused with setup (clipSetupTriangles).
void clipTriangles(const DrawCall& draw, const TransformedVertices& v, const Viewport& vp,
                   uint32_t first, uint32_t last, ClipOutput& out);
// Clips submitted triangle t (its indices idx, in range; not trivially accepted or rejected)
// and appends its fan to out.
void clipTriangle(const DrawCall& draw, const TransformedVertices& v, const Viewport& vp,
                  uint32_t t, const uint32_t idx[3], ClipOutput& out);
// Throws the error of an index beyond the draw's vertices.
[[noreturn]] void indexOutOfRange(const ClipOutput& out, uint32_t index, size_t vertices);

// setup: fixed-point edge functions and interpolation planes.
//
// Edge e covers pixel (i, j) iff F_e(i, j) = A[e] i + B[e] j + K[e] >= 0; the top-left
// rule is folded into K. Planes are p[0] * (x - minX) + p[1] * (y - minY) + p[2] at the
// pixel centre (x, y) = (i + 0.5, j + 0.5). 128 bytes, aligned to them: two cache lines.
struct alignas(64) TriangleSetup {
  int32_t A[3], B[3];
  int64_t K[3];
  int16_t minX, minY, maxX, maxY; // pixels whose centres the bounding box holds, clamped
                                  // to the target (at most 8192 pixels on a side)
  float depth[3];                 // window depth
  float invW[3];                  // 1 / w
  float baryOverW[2][3];          // b1 / w, b2 / w (source barycentrics)
  uint32_t triangle;              // in the draw of its chunk
  uint32_t smallEdges;            // 1: every edge shorter than kSmallEdge on both axes, else 0
  // The triangle's vertex indices in the draw, for its attributes: read here, in the record's
  // second line, rather than from the draw's index array (one more line per triangle, whose
  // address waits on the record).
  uint32_t idx[3];
  uint32_t unused; // 0
};
static_assert(sizeof(TriangleSetup) == 128);

// Names the record's triangle: the submitted triangle t of the draw, and its vertex indices.
inline void setTriangle(TriangleSetup& s, const DrawCall& draw, uint32_t t) {
  s.triangle = t;
  for (int k = 0; k < 3; ++k)
    s.idx[k] = draw.indices[3 * size_t(t) + k];
  s.unused = 0;
}

// Sub-pixels (16 pixels): a triangle whose every edge is shorter than this on both axes has edge
// functions far inside 32 bits over its bounding box, which the rasteriser's small path needs.
inline constexpr int32_t kSmallEdge = 1 << 12;

// A triangle whose box holds at most this many pixel centres is tested against each at setup,
// and dropped if it covers none: a fifth of the paper's scene's triangles would otherwise be
// set up, binned and rasterised for nothing.
inline constexpr int kFewCentres = 4;

struct SetupCounts {
  uint64_t culled = 0; // back faces and zero-area triangles
};

// bin: the tiles each triangle may cover, in submission order.
struct TileGrid {
  int tileSize = 64;
  int tilesX = 0, tilesY = 0;
  // ceil(2^32 / tileSize): pixel / tileSize as a multiplication, exact for pixels below
  // 2^24 (the error of the reciprocal is below tileSize <= 256), without a division per
  // triangle.
  uint64_t reciprocal = 0;
  int tileOf(int pixel) const {
    return static_cast<int>((static_cast<uint64_t>(pixel) * reciprocal) >> 32);
  }
};
TileGrid makeTileGrid(int tileSize, int width, int height);

// A chunk's triangles by tile, in submission order: the indices (into the chunk's set-up
// records) binned to tile t are tile(t), once sorted. reset(tiles) starts a chunk's binning on a
// grid of that many tiles; binning appends (tile, index) pairs and counts each tile's; sortByTile
// then orders them by tile, stably (a counting sort, whose counting pass the binning has done: a
// million triangles drew 3 % faster so; docs/benchmarks.md, the ninth sitting). Its memory is the
// chunk's largest number of pairs so far, whichever tiles they fell in: a frame whose triangles
// fall in other tiles than the last one's reuses it (per-tile lists would each keep the most that
// tile ever had, and grow as the view wanders).
struct ChunkBins {
  std::vector<uint64_t> pairs; // tile << 32 | index, as binned
  // Per tile and one more: as binned, first[t + 1] counts tile t's pairs; sorted, first[t] is
  // where its indices start in items.
  std::vector<uint32_t> first;
  std::vector<uint32_t> items;
  std::vector<uint32_t> cursor;

  void reset(size_t tiles) {
    pairs.clear();
    first.assign(tiles + 1, 0);
  }
  void add(size_t tile, uint32_t index) {
    pairs.push_back(uint64_t(tile) << 32 | index);
    ++first[tile + 1];
  }
  void sortByTile();
  bool empty() const { return pairs.empty(); }
  std::span<const uint32_t> tile(size_t t) const {
    return {items.data() + first[t], first[t + 1] - first[t]};
  }
};

// The tiles of a triangle whose bounding box spans several (bin.cpp).
void binTriangleSpanning(const TriangleSetup& t, uint32_t index, const TileGrid& grid, int tx0,
                         int tx1, int ty0, int ty1, ChunkBins& bins);

// Bins index by its box: to its one tile, or by spanning(tx0, tx1, ty0, ty1) (which calls
// binTriangleSpanning) when the box reaches over several.
template <class Spanning>
inline void binBox(int minX, int minY, int maxX, int maxY, uint32_t index, const TileGrid& grid,
                   ChunkBins& bins, Spanning&& spanning) {
  const int tx0 = grid.tileOf(minX), tx1 = grid.tileOf(maxX);
  const int ty0 = grid.tileOf(minY), ty1 = grid.tileOf(maxY);
  if (tx0 == tx1 && ty0 == ty1)
    bins.add(static_cast<size_t>(ty0) * grid.tilesX + tx0, index);
  else
    spanning(tx0, tx1, ty0, ty1);
}

// Bins index to every tile the triangle may cover.
inline void binTriangle(const TriangleSetup& t, uint32_t index, const TileGrid& grid,
                        ChunkBins& bins) {
  binBox(t.minX, t.minY, t.maxX, t.maxY, index, grid, bins,
         [&](int tx0, int tx1, int ty0, int ty1) {
           binTriangleSpanning(t, index, grid, tx0, tx1, ty0, ty1, bins);
         });
}

// Sets up the clipper's triangles and bins each as it is set up; culled ones are left
// out. out holds the set-up records, indexed by the bins (it only grows: its size is a
// high-water mark, not the count; the records are written with non-temporal stores,
// which do not first fetch the lines that the other cores read in the last frame).
// This is the plain statement, one triangle at a time (setup.cpp); returns the records
// written. The pipeline runs clipSetupTriangles instead.
uint32_t setupTriangles(const ClipOutput& in, const DrawCall& draw, const TransformedVertices& v,
                        const Viewport& vp, const TileGrid& grid, std::vector<TriangleSetup>& out,
                        ChunkBins& bins, SetupCounts& counts);

// clip and setup fused, one SIMD kernel per target (setup-inl.h): the triangles [first, last)
// of the draw, a lane each, trivially accepted or rejected by their outcodes and set up in
// lanes; the ones that need clipping clipped by clipTriangle into `clipped` (its refs and
// triangles are only theirs; draw names the draw in errors) and set up in their place. The
// records, bins and counts are those of clipTriangles then setupTriangles, bit for bit;
// afterClip gets the triangles the clipper passes on (ClipOutput::refs.size() there), and
// clipped.needClipping counts as there. Returns the records written.
struct ClipSetupCounts;
using ClipSetupTrianglesFn = uint32_t (*)(const DrawCall& draw, const TransformedVertices& v,
                                          const Viewport& vp, uint32_t first, uint32_t last,
                                          const TileGrid& grid, ClipOutput& clipped,
                                          std::vector<TriangleSetup>& out, ChunkBins& bins,
                                          ClipSetupCounts& counts);

struct ClipSetupCounts {
  uint64_t afterClip = 0; // the triangles the clipper passes on
  SetupCounts setup;
  uint64_t clippedInLanes = 0; // submitted triangles the fused kernel clipped in lanes (for tests)
};

// Sets up one triangle that the clipper made (all but s.triangle); false when it is culled
// (counted) or covers no pixel centre.
bool setupClipped(const ClippedTriangle& c, bool cullBackFaces, const Viewport& vp,
                  TriangleSetup& s, SetupCounts& counts);

// Set-up records are stored without reading their cache lines first (SSE2 non-temporal
// stores where the compiler targets it, a plain copy elsewhere); streamingDone() after
// the last. Not Highway's Stream: that is an op of a SIMD target, and the records are
// written the same way by every target's setup.
//
// storeStreamingChunks stores the record whose 16-byte chunk c is at chunks + c * chunkStride +
// 16 l (kRecordChunks of them, each 16-byte aligned): setup's lanes lay their records out so,
// chunk by chunk (setup-inl.h). storeStreaming stores a record as it is.
inline constexpr size_t kRecordChunks = sizeof(TriangleSetup) / 16;
inline void storeStreamingChunks(const unsigned char* chunks, size_t chunkStride, size_t l,
                                 TriangleSetup& dst) {
#if defined(__SSE2__)
  static_assert(sizeof(TriangleSetup) % 16 == 0 && alignof(TriangleSetup) >= 16);
  __m128i* to = reinterpret_cast<__m128i*>(&dst);
  for (size_t c = 0; c < kRecordChunks; ++c)
    _mm_stream_si128(to + c, _mm_load_si128(reinterpret_cast<const __m128i*>(
                                 chunks + c * chunkStride + 16 * l)));
#else
  unsigned char* to = reinterpret_cast<unsigned char*>(&dst);
  for (size_t c = 0; c < kRecordChunks; ++c)
    std::memcpy(to + 16 * c, chunks + c * chunkStride + 16 * l, 16);
#endif
}
inline void storeStreaming(const TriangleSetup& s, TriangleSetup& dst) {
  storeStreamingChunks(reinterpret_cast<const unsigned char*>(&s), 16, 0, dst);
}
inline void streamingDone() {
  hwy::FlushStream(); // the records are visible to the other threads once the task ends
}

// rasterise -> depth -> shade, per tile: one Highway kernel per SIMD target.
struct ShadeInputs {
  const DrawState* state;
  // The draw's attributes and the triangle's three indices into them, read only when a
  // fragment is shaded (a triangle that the depth test rejects never loads them).
  const glm::vec4* colors;  // per vertex, when hasColors (else the draw's colour is used)
  const glm::vec3* normals; // per vertex, when hasNormals
  const glm::vec2* uvs;     // per vertex, when the draw has them
  const uint32_t* idx;
  bool hasColors, hasNormals;
  glm::vec3 light; // normalised
  uint32_t primitiveId;
};

struct TileRect {
  int x0, y0, x1, y1; // pixels [x0, x1) x [y0, y1), x0 and y0 multiples of 8
};

// What the rasterise and shade kernels branch on, per fragment group. The kernels are compiled
// twice: for any state (kCommon false: every value read from the draw), and for the common one,
// the paper's and the benchmark's draw (kCommon true: the values below are constants, so the
// branches and the reloads of the state go): the depth test Less with depth writes, colour
// written unblended, Lambert shading of the draw's colour with vertex normals. Both compile the
// same operations for the same state, so their pixels are the same bit for bit.
template <bool kCommon>
struct Modes {
  const DrawState& s;
  const ShadeInputs& in;
  bool depthTest() const { return kCommon || s.depthTest; }
  bool writeDepth() const { return kCommon || (s.depthTest && s.depthWrite); }
  DepthFunc depthFunc() const { return kCommon ? DepthFunc::Less : s.depthFunc; }
  bool colorWrite() const { return kCommon || s.colorWrite; }
  Blend blend() const { return kCommon ? Blend::None : s.blend; }
  Shading shading() const { return kCommon ? Shading::Lambert : s.shading; }
  bool hasColors() const { return !kCommon && in.hasColors; }
  bool hasNormals() const { return kCommon || in.hasNormals; }
};
// Whether the draw's state is the one Modes<true> fixes.
inline bool isCommonState(const DrawState& s, const ShadeInputs& in) {
  return s.depthTest && s.depthFunc == DepthFunc::Less && s.depthWrite && s.colorWrite &&
         s.blend == Blend::None && s.shading == Shading::Lambert && !in.hasColors && in.hasNormals;
}

// How many records ahead of the one being drawn a tile's set-up records are asked for (both their
// cache lines: setup streamed them to memory): within a bin by the rasterise kernel, and across
// the tile's bins, from one chunk's to the next, by the tile loop (pipeline.cpp).
inline constexpr size_t kRecordsAhead = 8;

// Draws the set-up records that `bin` lists (indices into setups, in submission order) of one
// draw into the part of fb inside rect. `in` holds the draw's inputs; the kernel sets its idx and
// primitiveId per triangle. Returns the fragments written.
using RasterizeBinFn = uint64_t (*)(const TriangleSetup* setups, std::span<const uint32_t> bin,
                                    const DrawCall& draw, ShadeInputs in, const TileRect& rect,
                                    Framebuffer& fb);
// The kernels of one SIMD target. rasterizeBinAnyState is the rasterise kernel compiled for any
// state (Modes<false>), which rasterizeBin runs for every state but the common one: the tests hold
// the common one to it.
struct Kernels {
  TransformVerticesFn transformVertices;
  ClipSetupTrianglesFn clipSetupTriangles;
  RasterizeBinFn rasterizeBin;
  RasterizeBinFn rasterizeBinAnyState;
};
Kernels kernels(Isa isa);

} // namespace raster::detail
