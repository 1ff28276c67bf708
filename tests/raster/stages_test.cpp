// The internal stages (raster/src/stages.h) against plain statements of what they compute.
//
// The vertex stage's SIMD kernels (raster/src/vertex-inl.h): the clip-space position in glm's
// order, the outcodes, the user planes' distances and, for vertices inside every plane, the
// clipper's own toWindow, bit for bit, on every target the CPU has, for every length of the last
// partial group.
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>
#include <tbb/task_arena.h>

#include "../../raster/src/affine.h"
#include "../../raster/src/stages.h"

using namespace raster;
using namespace raster::detail;

namespace {

struct Expected {
  glm::vec4 clip;
  uint32_t code;
  float dist[kMaxClipPlanes];
};

Expected reference(const DrawCall& d, const Viewport& vp, const glm::vec3& p) {
  const glm::mat4 m(d.clipFromObject);
  Expected e{};
  const glm::vec4 c = m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3];
  e.clip = c;
  uint32_t code = 0;
  code |= (c.x < -vp.guardX * c.w) ? kGuardLeft : 0u;
  code |= (c.x > vp.guardX * c.w) ? kGuardRight : 0u;
  code |= (c.y < -vp.guardY * c.w) ? kGuardBottom : 0u;
  code |= (c.y > vp.guardY * c.w) ? kGuardTop : 0u;
  code |= (c.z < -c.w) ? kNear : 0u;
  code |= (c.z > c.w) ? kFar : 0u;
  code |= !(c.w >= kMinW) ? kPositiveW : 0u;
  for (int i = 0; i < kMaxClipPlanes; ++i) {
    if (!(d.clipPlaneMask & (1u << i)))
      continue;
    const glm::vec4 pl(d.clipPlanes[i] * d.eyeFromObject);
    e.dist[i] = pl.x * p.x + pl.y * p.y + pl.z * p.z + pl.w;
    code |= !(e.dist[i] >= 0.0f) ? (1u << (kFirstUserPlane + i)) : 0u;
  }
  if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z) || !std::isfinite(c.w))
    code |= kNotFinite;
  e.code = code;
  return e;
}

// A perspective matrix whose eye plane is z = 2, slightly rotated, so that w varies.
glm::dmat4 slantedPerspective() {
  glm::dmat4 m(1.0);
  m[0] = {1.3, 0.1, 0.02, 0.0};
  m[1] = {-0.2, 1.1, 0.03, 0.0};
  m[2] = {0.05, 0.07, -1.01, -0.5};
  m[3] = {0.1, -0.05, 0.9, 1.0};
  return m;
}

bool same(float a, float b) {
  return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b);
}

} // namespace

TEST_CASE("the vertex stage's SIMD kernels equal the scalar transform and toWindow bit for bit",
          "[raster][isa]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-3.0f, 3.0f);
  std::vector<glm::vec3> positions;
  for (int i = 0; i < 1500; ++i)
    positions.emplace_back(coord(rng), coord(rng), coord(rng));
  // Vertices on the eye plane, behind it, far outside the guard band, and not finite.
  positions.emplace_back(0.0f, 0.0f, 2.0f);
  positions.emplace_back(0.5f, -0.5f, 2.0f + 1e-7f);
  positions.emplace_back(1e30f, 1.0f, -1.0f);
  positions.emplace_back(std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f);
  positions.emplace_back(0.0f, std::numeric_limits<float>::infinity(), 0.0f);

  DrawCall d;
  d.positions = positions;
  d.clipFromObject = slantedPerspective();
  d.eyeFromObject = glm::dmat4(1.0);
  d.clipPlanes[1] = {0.3, -1.0, 0.2, 0.4};
  d.clipPlanes[5] = {-0.7, 0.1, 1.0, 1.5};
  d.clipPlaneMask = (1u << 1) | (1u << 5);

  const Viewport vp = makeViewport(1024, 768);
  // The set exercises both paths: inside every plane, and outside some.
  int inside = 0;
  for (const glm::vec3& p : positions)
    inside += reference(d, vp, p).code == 0;
  REQUIRE(inside > 100);
  REQUIRE(inside < static_cast<int>(positions.size()) - 100);
  for (Isa isa : supportedIsas()) {
    CAPTURE(toString(isa));
    const TransformVerticesFn kernel = kernels(isa).transformVertices;
    // Every start and length of a short range (partial groups of every size), then all.
    for (size_t first : {size_t(0), size_t(3), size_t(17)})
      for (size_t last : {first, first + 1, first + 5, first + 8, first + 13, positions.size()}) {
        TransformedVertices tv;
        const size_t n = positions.size();
        tv.clip.assign(n, glm::vec4(-7.0f));
        tv.planeDistances.assign(n * kMaxClipPlanes, -7.0f);
        tv.outcodes.assign(n, 0xDEADu);
        const ProjectedVertex untouched{glm::i32vec2(-7), -7.0, -7.0};
        tv.projected.assign(n, untouched);
        const uint32_t any = kernel(d, vp, first, last, tv);
        uint32_t wantAny = 0; // the OR of the outcodes written
        for (size_t v = first; v < last; ++v)
          wantAny |= reference(d, vp, positions[v]).code;
        REQUIRE(any == wantAny);
        for (size_t v = 0; v < n; ++v) {
          CAPTURE(first, last, v);
          if (v < first || v >= last) { // untouched
            REQUIRE(tv.outcodes[v] == 0xDEADu);
            REQUIRE(std::memcmp(&tv.projected[v], &untouched, sizeof untouched) == 0);
            continue;
          }
          const Expected e = reference(d, vp, positions[v]);
          REQUIRE(tv.outcodes[v] == e.code);
          for (int k = 0; k < 4; ++k)
            REQUIRE(same(tv.clip[v][k], e.clip[k]));
          // The planes up to the last enabled one, a disabled one 0; none beyond it written.
          for (int i = 0; i < kMaxClipPlanes; ++i)
            REQUIRE(same(tv.planeDistances[i * n + v], i >= userPlaneCount(d.clipPlaneMask) ? -7.0f
                                                       : (d.clipPlaneMask >> i) & 1 ? e.dist[i]
                                                                                    : 0.0f));
          if (e.code == 0) {
            const WindowVertex w = toWindow(e.clip, vp);
            REQUIRE(tv.projected[v].XY == w.XY);
            REQUIRE(std::bit_cast<uint64_t>(tv.projected[v].z) == std::bit_cast<uint64_t>(w.z));
            REQUIRE(std::bit_cast<uint64_t>(tv.projected[v].invW) ==
                    std::bit_cast<uint64_t>(w.invW));
          }
        }
      }
  }
}

TEST_CASE("the affine parallel loop runs every item exactly once, whatever the threads",
          "[raster]") {
  std::mt19937 rng(7);
  for (int arenaThreads : {1, 2, 3, 8})
    for (int threads : {0, 1, 2, 3, 8, 16})
      for (size_t n : {0, 1, 2, 7, 64, 1000})
        for (bool byLoad : {false, true}) {
          CAPTURE(arenaThreads, threads, n, byLoad);
          std::vector<uint64_t> load(n);
          for (auto& l : load)
            l = rng() % 4 == 0 ? rng() % 1000 : rng() % 10;
          const Shares shares = byLoad ? loadShares(load, threads) : evenShares(n, threads);
          REQUIRE(shares.count() == std::max<size_t>(1, std::min<size_t>(std::max(threads, 1), n)));
          REQUIRE(shares.items.size() == n);
          // Each share a contiguous run of the items (in some order), the shares in order.
          for (size_t s = 0; s < shares.count(); ++s) {
            std::vector<uint32_t> own(shares.items.begin() + shares.start[s],
                                      shares.items.begin() + shares.start[s + 1]);
            std::sort(own.begin(), own.end());
            for (size_t k = 0; k < own.size(); ++k)
              REQUIRE(own[k] == shares.start[s] + k);
          }
          std::vector<std::atomic<int>> runs(n);
          // Uneven items, so that threads steal.
          tbb::task_arena(arenaThreads).execute([&] {
            forEachAffine(shares, [&](size_t i) {
              volatile double x = 0;
              for (size_t k = 0; k < 20 * load[i]; ++k)
                x = x + 1.0;
              runs[i].fetch_add(1);
            });
          });
          bool once = true;
          for (const auto& r : runs)
            once = once && r.load() == 1;
          CHECK(once);
        }
}

TEST_CASE("the affine parallel loop passes on an item's exception and stops taking items",
          "[raster]") {
  for (int threads : {1, 2, 4}) {
    CAPTURE(threads);
    std::atomic<int> ran{0};
    auto loop = [&] {
      tbb::task_arena(threads).execute([&] {
        forEachAffine(evenShares(1000, threads), [&](size_t i) {
          ran.fetch_add(1);
          if (i == 3)
            throw std::runtime_error("item 3");
          volatile double x = 0; // a few microseconds an item: far longer than the throw
          for (int k = 0; k < 5000; ++k)
            x = x + 1.0;
        });
      });
    };
    REQUIRE_THROWS_WITH(loop(), "item 3");
    // On one thread the items run in order, so nothing after the failing one runs.
    if (threads == 1)
      CHECK(ran.load() == 4);
    CHECK(ran.load() < 1000);
  }
}

TEST_CASE("shares by load: contiguous, of about equal load, each with its heavy items first and "
          "its lightest last",
          "[raster]") {
  // Loads as the paper's scene's tiles: light, two of them less so, then four dense ones in two
  // pairs.
  std::vector<uint64_t> load(48, 64);
  load[19] = 9090;
  load[20] = 14889;
  load[27] = 11106;
  load[28] = 11564;
  load[5] = 400;
  load[33] = 300;
  const Shares two = loadShares(load, 2);
  REQUIRE(two.count() == 2);
  CHECK(two.start[1] == 21); // 0 .. 20 hold 25,531 of 50,037; tile 21's middle is past half
  // The dense tiles first in each share, then the others, the heavier first (the other thread
  // takes from the far end), those of one load in their order.
  CHECK(two.items[0] == 19);
  CHECK(two.items[1] == 20);
  CHECK(two.items[2] == 5);
  CHECK(two.items[3] == 0);
  CHECK(two.items[4] == 1);
  CHECK(two.items[21] == 27);
  CHECK(two.items[22] == 28);
  CHECK(two.items[23] == 33);
  CHECK(two.items[24] == 21);
  // One share: its dense tiles first, the rest in their order (nothing to take from its end).
  const Shares one = loadShares(load, 1);
  REQUIRE(one.count() == 1);
  CHECK(one.items[4] == 0);
  CHECK(one.items[9] == 5);
  // No load at all: shares by count.
  const Shares none = loadShares(std::vector<uint64_t>(10, 0), 3);
  CHECK(none.start == std::vector<size_t>{0, 3, 6, 10});
}

TEST_CASE("cuts by time: runs of equal time by the last frame's parts, by count without them",
          "[raster]") {
  using V = std::vector<uint64_t>;
  CHECK(cutsByTime(100, 2, {}, {}) == V{0, 50, 100});
  CHECK(cutsByTime(10, 3, {}, {}) == V{0, 3, 6, 10});
  // Parts of equal time: the cuts by count.
  CHECK(cutsByTime(100, 2, V{25, 50, 75, 100}, V{7, 7, 7, 7}) == V{0, 50, 100});
  // One slow part: its time spread over its items, the cut inside it.
  CHECK(cutsByTime(100, 2, V{40, 60, 100}, V{10, 60, 10}) == V{0, 50, 100});
  CHECK(cutsByTime(100, 2, V{40, 60, 100}, V{10, 30, 40}) == V{0, 60, 100});
  CHECK(cutsByTime(100, 2, V{40, 60, 100}, V{50, 10, 20}) == V{0, 32, 100});
  CHECK(cutsByTime(100, 2, V{40, 60, 100}, V{30, 10, 40}) == V{0, 60, 100});
  CHECK(cutsByTime(100, 4, V{50, 100}, V{300, 100}) == V{0, 16, 33, 50, 100});
  // Parts that do not end at the total (another frame's), or took no time: by count.
  CHECK(cutsByTime(100, 2, V{40, 90}, V{5, 5}) == V{0, 50, 100});
  CHECK(cutsByTime(100, 2, V{50, 100}, V{0, 0}) == V{0, 50, 100});
  // Every cut in order and within the items, whatever the times.
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const uint64_t total = 1 + rng() % 5000;
    V ends, ns;
    for (uint64_t e = 0; e < total;) {
      e = std::min(total, e + 1 + rng() % 700);
      ends.push_back(e);
      ns.push_back(rng() % 3 ? rng() % 100000 : 0);
    }
    const size_t k = 1 + rng() % 8;
    const V cut = cutsByTime(total, k, ends, ns);
    REQUIRE(cut.size() == k + 1);
    REQUIRE(cut.front() == 0);
    REQUIRE(cut.back() == total);
    for (size_t s = 0; s < k; ++s)
      REQUIRE(cut[s] <= cut[s + 1]);
  }
}

TEST_CASE("a pixel's tile by the grid's reciprocal equals the division for every tile size",
          "[raster]") {
  for (int size = kBlockSize; size <= 256; size += kBlockSize) {
    const TileGrid grid = makeTileGrid(size, kMaxTargetSize, kMaxTargetSize);
    for (int pixel = 0; pixel <= kMaxTargetSize; ++pixel)
      if (grid.tileOf(pixel) != pixel / size)
        FAIL("tile size " << size << ", pixel " << pixel);
    REQUIRE(grid.tilesX == (kMaxTargetSize + size - 1) / size);
  }
}

TEST_CASE("a chunk's bins: each tile's indices in binning order, the memory that of the most "
          "pairs whichever tiles they fall in",
          "[raster]") {
  std::mt19937 rng(5);
  ChunkBins bins;
  size_t capacity = 0;
  for (int frame = 0; frame < 50; ++frame) {
    const size_t tiles = frame < 25 ? 192 : 12; // the grid may change between frames
    std::vector<std::vector<uint32_t>> want(tiles);
    bins.reset(tiles);
    for (uint32_t i = 0; i < 3000; ++i) {
      // A frame's triangles crowd into a few tiles, other ones each frame.
      const size_t tile = (frame * 7 + rng() % 3) % tiles;
      bins.add(tile, i);
      want[tile].push_back(i);
      if (rng() % 4 == 0) { // a triangle over two tiles
        const size_t other = (tile + 1) % tiles;
        bins.add(other, i);
        want[other].push_back(i);
      }
    }
    bins.sortByTile();
    for (size_t t = 0; t < tiles; ++t) {
      const std::span<const uint32_t> got = bins.tile(t);
      REQUIRE(std::vector<uint32_t>(got.begin(), got.end()) == want[t]);
    }
    const size_t now = bins.pairs.capacity() + bins.items.capacity();
    if (frame == 5)
      capacity = now;
    if (frame > 5) // at most 3,000 x 2 pairs a frame, the vectors grown to that by now
      REQUIRE(now <= capacity);
  }
  bins.reset(4);
  bins.sortByTile();
  for (size_t t = 0; t < 4; ++t)
    REQUIRE(bins.tile(t).empty());
}

namespace {

bool sameRecord(const TriangleSetup& a, const TriangleSetup& b) {
  bool same = a.minX == b.minX && a.minY == b.minY && a.maxX == b.maxX && a.maxY == b.maxY &&
              a.triangle == b.triangle && a.smallEdges == b.smallEdges && a.unused == b.unused;
  for (int k = 0; k < 3; ++k) {
    same &= a.A[k] == b.A[k] && a.B[k] == b.B[k] && a.K[k] == b.K[k] && a.idx[k] == b.idx[k];
    same &= std::bit_cast<uint32_t>(a.depth[k]) == std::bit_cast<uint32_t>(b.depth[k]);
    same &= std::bit_cast<uint32_t>(a.invW[k]) == std::bit_cast<uint32_t>(b.invW[k]);
    for (int p = 0; p < 2; ++p)
      same &=
          std::bit_cast<uint32_t>(a.baryOverW[p][k]) == std::bit_cast<uint32_t>(b.baryOverW[p][k]);
  }
  return same;
}

// Uniform in [-r, r], from a test's generator.
struct Around {
  std::mt19937& rng;
  std::uniform_real_distribution<float> unit{0.0f, 1.0f};
  float operator()(float r) { return (2.0f * unit(rng) - 1.0f) * r; }
};

} // namespace

namespace {

// Holds every ISA's fused clip and setup kernel, on triangles [first, first + count) of d, to the
// plain clipper's and setup's records, bins and counts (part, want, wantN, wantBins, wantCounts).
void requireFusedAsPlain(const DrawCall& d, const TransformedVertices& tv, const Viewport& vp,
                         const TileGrid& grid, uint32_t first, uint32_t count,
                         const ClipOutput& part, const std::vector<TriangleSetup>& want,
                         uint32_t wantN, const ChunkBins& wantBins, const SetupCounts& wantCounts,
                         std::optional<uint64_t> wantInLanes = std::nullopt) {
  for (Isa isa : supportedIsas()) {
    CAPTURE(toString(isa));
    ClipOutput clipped;
    std::vector<TriangleSetup> got;
    ChunkBins gotBins;
    gotBins.reset(size_t(grid.tilesX) * grid.tilesY);
    ClipSetupCounts gotCounts;
    const uint32_t gotN = kernels(isa).clipSetupTriangles(d, tv, vp, first, first + count, grid,
                                                          clipped, got, gotBins, gotCounts);
    REQUIRE(gotN == wantN);
    REQUIRE(gotCounts.afterClip == part.refs.size());
    REQUIRE(clipped.needClipping == part.needClipping);
    REQUIRE(gotCounts.setup.culled == wantCounts.culled);
    REQUIRE(gotBins.pairs == wantBins.pairs);
    REQUIRE(gotBins.first == wantBins.first); // each tile's count, kept as binned
    if (wantInLanes)
      REQUIRE(gotCounts.clippedInLanes == *wantInLanes);
    for (uint32_t i = 0; i < gotN; ++i) {
      CAPTURE(i);
      REQUIRE(sameRecord(got[i], want[i]));
    }
  }
}

} // namespace

TEST_CASE("the fused clip and setup kernels give the plain clipper's and setup's records, bins "
          "and counts bit for bit",
          "[raster][isa]") {
  // Triangles of a pixel or less, of a few pixels and spanning tiles, degenerate ones, both
  // facings, ones across the guard band, near, far and a user plane (clipped, in every lane
  // position), ones wholly outside, shared vertices and a vertex that is not finite.
  std::mt19937 rng(11);
  Around around{rng};
  DrawCall d;
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
  for (int t = 0; t < 6000; ++t) {
    const int kind = static_cast<int>(rng() % 8);
    const glm::vec3 c(around(1.3f), around(1.3f), around(0.6f));
    const float r = kind == 0 ? 0.0015f : kind == 1 ? 0.01f : kind == 2 ? 0.3f : 0.0f;
    uint32_t v[3];
    for (int k = 0; k < 3; ++k) {
      glm::vec3 p = c;
      if (kind <= 2)
        p += glm::vec3(around(r), around(r), around(r));
      else if (kind == 3) // across the guard band, near or far
        p += glm::vec3(around(40.0f), around(40.0f), around(3.0f));
      else if (kind == 4) // degenerate: on a line
        p += glm::vec3(0.003f * k, 0.001f * k, 0.0f);
      else if (kind == 5 && !indices.empty()) { // an earlier triangle's vertex
        v[k] = indices[rng() % indices.size()];
        continue;
      } else if (kind == 6 && k == 2)
        p.x = std::numeric_limits<float>::quiet_NaN();
      else
        p += glm::vec3(around(0.05f), around(0.05f), around(0.05f));
      positions.push_back(p);
      v[k] = static_cast<uint32_t>(positions.size() - 1);
    }
    indices.insert(indices.end(), v, v + 3);
  }
  d.positions = positions;
  d.indices = indices;
  d.clipFromObject = slantedPerspective();
  d.eyeFromObject = glm::dmat4(1.0);
  d.clipPlanes[2] = {0.3, -1.0, 0.2, 0.9};
  const Viewport vp = makeViewport(1024, 768);
  const TileGrid grid = makeTileGrid(64, 1024, 768);
  const size_t tiles = size_t(grid.tilesX) * grid.tilesY;
  const uint32_t triangles = static_cast<uint32_t>(indices.size() / 3);
  for (uint32_t planes : {0u, 1u << 2})
    for (bool cull : {false, true}) {
      d.clipPlaneMask = planes;
      d.state.cullBackFaces = cull;
      TransformedVertices tv;
      const size_t n = positions.size();
      tv.clip.resize(n);
      tv.planeDistances.resize(n * static_cast<size_t>(userPlaneCount(planes)));
      tv.outcodes.resize(n);
      tv.projected.resize(n);
      kernels(Isa::Scalar).transformVertices(d, vp, 0, n, tv);
      // Every start of a short run of triangles (partial lane groups of every size), then all.
      for (uint32_t first : {0u, 1u, 5u, 13u})
        for (uint32_t count : {1u, 3u, 7u, 16u, 29u, triangles - first}) {
          ClipOutput part;
          clipTriangles(d, tv, vp, first, first + count, part);
          std::vector<TriangleSetup> want;
          ChunkBins wantBins;
          wantBins.reset(tiles);
          SetupCounts wantCounts;
          const uint32_t wantN = setupTriangles(part, d, tv, vp, grid, want, wantBins, wantCounts);
          if (count == triangles - first) { // the set exercises every outcome
            CAPTURE(planes, cull);
            REQUIRE(part.needClipping > count / 20);
            REQUIRE(part.refs.size() < count - count / 20); // some rejected outright
            REQUIRE(wantCounts.culled >
                    (cull ? count / 10 : count / 100)); // back faces, or zero area
            REQUIRE(wantN > count / 8);
            REQUIRE(wantN + wantCounts.culled < part.refs.size()); // some hold no pixel centre
            // A record whose box holds at most kFewCentres centres covers one of them.
            size_t few = 0;
            for (uint32_t r = 0; r < wantN; ++r) {
              const TriangleSetup& t = want[r];
              const int w = t.maxX - t.minX + 1, h = t.maxY - t.minY + 1;
              if (w * h > kFewCentres)
                continue;
              ++few;
              bool covers = false;
              for (int j = t.minY; j <= t.maxY; ++j)
                for (int i = t.minX; i <= t.maxX; ++i) {
                  bool in = true;
                  for (int e = 0; e < 3; ++e)
                    in &= int64_t(t.A[e]) * i + int64_t(t.B[e]) * j + t.K[e] >= 0;
                  covers |= in;
                }
              CAPTURE(r);
              REQUIRE(covers);
            }
            REQUIRE(few > 0);
            // Each record names its triangle's vertices, for the rasteriser's attribute reads.
            for (uint32_t r = 0; r < wantN; ++r)
              for (int k = 0; k < 3; ++k)
                REQUIRE(want[r].idx[k] == d.indices[3 * size_t(want[r].triangle) + k]);
          }
          CAPTURE(planes, cull, first, count);
          requireFusedAsPlain(d, tv, vp, grid, first, count, part, want, wantN, wantBins,
                              wantCounts);
        }
    }
}

TEST_CASE("the fused kernels clip triangles that one user plane alone cuts as the clipper does, "
          "ties and corners on the plane included",
          "[raster][isa]") {
  // The plane z = 1/4 (exact distances: z - 1/4 for z a multiple of 1/64). Corners on the plane,
  // pairs at equal distances on either side (the clipper's tie, broken by its lexicographic
  // order), and ones at any distance; one corner inside or two (a triangle or a quad), both
  // facings, in every lane position; with a second plane enabled that cuts none of them, and
  // some triangles that both planes cut.
  std::mt19937 rng(23);
  Around around{rng};
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
  const float steps[] = {0.25f, 0.25f + 1 / 64.0f, 0.25f - 1 / 64.0f, 0.25f + 3 / 64.0f,
                         0.25f - 3 / 64.0f};
  for (int t = 0; t < 4000; ++t) {
    const glm::vec3 c(around(1.0f), around(0.8f), 0.25f);
    const float r = t % 3 == 0 ? 0.004f : 0.06f;
    for (int k = 0; k < 3; ++k) {
      glm::vec3 p = c + glm::vec3(around(r), around(r), 0.0f);
      p.z = rng() % 3 == 0 ? 0.25f + around(0.1f) : steps[rng() % 5];
      if (t % 97 == 0)
        p.x = 5.0f; // outside the guard band too
      positions.push_back(p);
      indices.push_back(static_cast<uint32_t>(positions.size() - 1));
    }
  }
  DrawCall d;
  d.positions = positions;
  d.indices = indices;
  d.clipFromObject = slantedPerspective();
  d.eyeFromObject = glm::dmat4(1.0);
  d.clipPlanes[0] = {0.0, 1.0, 0.0, 3.0}; // y >= -3: cuts none
  d.clipPlanes[1] = {0.0, 0.0, 1.0, -0.25};
  d.clipPlaneMask = 0b11;
  const Viewport vp = makeViewport(1024, 768);
  const TileGrid grid = makeTileGrid(64, 1024, 768);
  const uint32_t triangles = static_cast<uint32_t>(indices.size() / 3);
  TransformedVertices tv;
  const size_t n = positions.size();
  tv.clip.resize(n);
  tv.planeDistances.resize(n * 2);
  tv.outcodes.resize(n);
  tv.projected.resize(n);
  kernels(Isa::Scalar).transformVertices(d, vp, 0, n, tv);
  // Which the set holds: triangles that the plane alone cuts, with one corner inside and with two,
  // with a corner on it, and with an edge whose ends are equally far from it.
  // The kernel clips in lanes those that the plane alone cuts and that have no tie.
  size_t alone = 0, oneInside = 0, twoInside = 0, onPlane = 0, ties = 0;
  std::vector<uint8_t> inLanes(triangles, 0);
  for (uint32_t t = 0; t < triangles; ++t) {
    uint32_t any = 0, all = ~0u;
    int inside = 0;
    bool on = false, tie = false;
    for (int k = 0; k < 3; ++k) {
      const uint32_t i = indices[3 * t + k], j = indices[3 * t + (k + 1) % 3];
      any |= tv.outcodes[i];
      all &= tv.outcodes[i];
      const float di = tv.planeDistances[n + i], dj = tv.planeDistances[n + j];
      inside += di >= 0.0f;
      on |= di == 0.0f;
      tie |= (di >= 0.0f) != (dj >= 0.0f) && std::abs(di) == std::abs(dj);
    }
    if (any != 1u << (kFirstUserPlane + 1) || all != 0)
      continue;
    ++alone;
    oneInside += inside == 1;
    twoInside += inside == 2;
    onPlane += on;
    ties += tie;
    inLanes[t] = !tie;
  }
  CAPTURE(alone, oneInside, twoInside, onPlane, ties);
  REQUIRE(oneInside > 300);
  REQUIRE(twoInside > 300);
  REQUIRE(onPlane > 100);
  REQUIRE(ties > 100);
  for (bool cull : {false, true}) {
    d.state.cullBackFaces = cull;
    for (uint32_t first : {0u, 3u})
      for (uint32_t count : {5u, 11u, triangles - first}) {
        CAPTURE(cull, first, count);
        ClipOutput part;
        clipTriangles(d, tv, vp, first, first + count, part);
        std::vector<TriangleSetup> want;
        ChunkBins wantBins;
        wantBins.reset(size_t(grid.tilesX) * grid.tilesY);
        SetupCounts wantCounts;
        const uint32_t wantN = setupTriangles(part, d, tv, vp, grid, want, wantBins, wantCounts);
        if (count == triangles - first)
          REQUIRE(wantN > count / 4);
        const uint64_t wantInLanes = static_cast<uint64_t>(
            std::count(inLanes.begin() + first, inLanes.begin() + first + count, uint8_t(1)));
        requireFusedAsPlain(d, tv, vp, grid, first, count, part, want, wantN, wantBins, wantCounts,
                            wantInLanes);
      }
  }
}

TEST_CASE("the fused clip and setup kernels give the same records when told that no vertex is "
          "outside a plane",
          "[raster][isa]") {
  // Triangles of a pixel or less to a few tiles, both facings, degenerate ones and shared
  // vertices, only those whose vertices are inside every plane kept: then the vertex stage's OR of
  // the outcodes is 0, and the fused kernel reads no outcode.
  std::mt19937 rng(5);
  Around around{rng};
  DrawCall all;
  all.clipFromObject = slantedPerspective();
  all.eyeFromObject = glm::dmat4(1.0);
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
  for (int t = 0; t < 3000; ++t) {
    const glm::vec3 c(around(1.3f), around(1.3f), around(0.6f));
    const int kind = static_cast<int>(rng() % 5);
    const float r = kind == 0 ? 0.0015f : kind == 1 ? 0.01f : kind == 2 ? 0.3f : 0.05f;
    for (int k = 0; k < 3; ++k) {
      if (kind == 3 && !indices.empty()) { // an earlier triangle's vertex
        indices.push_back(indices[rng() % indices.size()]);
        continue;
      }
      const glm::vec3 p = kind == 4 ? c + glm::vec3(0.003f * k, 0.001f * k, 0.0f) // on a line
                                    : c + glm::vec3(around(r), around(r), around(r));
      positions.push_back(p);
      indices.push_back(static_cast<uint32_t>(positions.size() - 1));
    }
  }
  all.positions = positions;
  all.indices = indices;
  const Viewport vp = makeViewport(1024, 768);
  auto transform = [&](const DrawCall& d, Isa isa, TransformedVertices& tv) {
    const size_t n = d.positions.size();
    tv.clip.resize(n);
    tv.outcodes.resize(n);
    tv.projected.resize(n);
    return kernels(isa).transformVertices(d, vp, 0, n, tv);
  };
  TransformedVertices tvAll;
  REQUIRE(transform(all, Isa::Scalar, tvAll) != 0); // some vertices outside
  // The inside vertices, renumbered, and the triangles of three of them.
  std::vector<glm::vec3> insidePositions;
  std::vector<uint32_t> insideIndices, renumbered(positions.size(), ~0u);
  for (size_t v = 0; v < positions.size(); ++v)
    if (tvAll.outcodes[v] == 0) {
      renumbered[v] = static_cast<uint32_t>(insidePositions.size());
      insidePositions.push_back(positions[v]);
    }
  for (size_t i = 0; i < indices.size(); i += 3)
    if (renumbered[indices[i]] != ~0u && renumbered[indices[i + 1]] != ~0u &&
        renumbered[indices[i + 2]] != ~0u)
      for (int k = 0; k < 3; ++k)
        insideIndices.push_back(renumbered[indices[i + k]]);
  DrawCall d = all;
  d.positions = insidePositions;
  d.indices = insideIndices;
  const uint32_t triangles = static_cast<uint32_t>(insideIndices.size() / 3);
  REQUIRE(triangles > 1000);
  const TileGrid grid = makeTileGrid(64, 1024, 768);
  const size_t tiles = size_t(grid.tilesX) * grid.tilesY;
  for (bool cull : {false, true}) {
    d.state.cullBackFaces = cull;
    for (Isa isa : supportedIsas()) {
      TransformedVertices tv;
      REQUIRE(transform(d, isa, tv) == 0);
      for (uint32_t first : {0u, 3u})
        for (uint32_t count : {5u, 16u, triangles - first}) {
          CAPTURE(toString(isa), cull, first, count);
          auto run = [&](uint32_t outcodesOr, std::vector<TriangleSetup>& out, ChunkBins& bins,
                         ClipSetupCounts& counts) {
            tv.outcodesOr = outcodesOr;
            ClipOutput clipped;
            bins.reset(tiles);
            const uint32_t n = kernels(isa).clipSetupTriangles(d, tv, vp, first, first + count,
                                                               grid, clipped, out, bins, counts);
            REQUIRE(clipped.needClipping == 0);
            return n;
          };
          std::vector<TriangleSetup> want, got;
          ChunkBins wantBins, gotBins;
          ClipSetupCounts wantCounts, gotCounts;
          const uint32_t wantN = run(~0u, want, wantBins, wantCounts); // outcodes read
          const uint32_t gotN = run(0u, got, gotBins, gotCounts);
          if (count == triangles - first) {
            REQUIRE(wantN > count / 8);
            REQUIRE(wantCounts.setup.culled > (cull ? count / 4 : 0));
          }
          REQUIRE(gotN == wantN);
          REQUIRE(gotCounts.afterClip == count);
          REQUIRE(wantCounts.afterClip == count);
          REQUIRE(gotCounts.setup.culled == wantCounts.setup.culled);
          REQUIRE(gotBins.pairs == wantBins.pairs);
          REQUIRE(gotBins.first == wantBins.first);
          for (uint32_t i = 0; i < gotN; ++i) {
            CAPTURE(i);
            REQUIRE(sameRecord(got[i], want[i]));
          }
        }
    }
  }
}

TEST_CASE("the fused clip and setup kernels report the first index out of range, as the clipper",
          "[raster][isa]") {
  DrawCall d;
  const std::vector<glm::vec3> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<uint32_t> indices = {0, 1, 2, 0, 2, 1, 0, 7, 1, 9, 0, 0};
  d.positions = positions;
  d.indices = indices;
  const Viewport vp = makeViewport(64, 64);
  const TileGrid grid = makeTileGrid(64, 64, 64);
  TransformedVertices tv;
  tv.clip.resize(3);
  tv.outcodes.resize(3);
  tv.projected.resize(3);
  kernels(Isa::Scalar).transformVertices(d, vp, 0, 3, tv);
  for (Isa isa : supportedIsas()) {
    CAPTURE(toString(isa));
    ClipOutput clipped;
    clipped.draw = 4;
    std::vector<TriangleSetup> out;
    ChunkBins bins;
    bins.reset(size_t(grid.tilesX) * grid.tilesY);
    ClipSetupCounts counts;
    REQUIRE_THROWS_WITH(
        kernels(isa).clipSetupTriangles(d, tv, vp, 0, 4, grid, clipped, out, bins, counts),
        "draw call 4: index 7 is out of range (3 vertices)");
  }
}

TEST_CASE("the rasterise kernel compiled for the common state draws what the one for any state "
          "draws, bit for bit",
          "[raster][isa]") {
  // Lambert with normals, depth Less, unblended: the state Modes<true> fixes. Triangles of one
  // to a few pixels (the small path) and of tens (the block path), overlapping, and some drawn
  // twice, so that a tie at equal depth decides which primitive id stays.
  std::mt19937 rng(5);
  Around around{rng};
  std::vector<glm::vec3> positions, normals;
  std::vector<uint32_t> indices;
  for (int t = 0; t < 3000; ++t) {
    if (t > 0 && rng() % 6 == 0) { // an earlier triangle again
      const size_t k = rng() % (indices.size() / 3);
      indices.insert(indices.end(), indices.begin() + 3 * k, indices.begin() + 3 * k + 3);
      continue;
    }
    const float r = rng() % 4 == 0 ? 0.15f : 0.012f;
    const glm::vec3 c(around(0.9f), around(0.9f), around(0.8f));
    for (int k = 0; k < 3; ++k) {
      positions.push_back(c + glm::vec3(around(r), around(r), around(r)));
      normals.push_back(glm::vec3(around(1.0f), around(1.0f), around(1.0f)));
      indices.push_back(static_cast<uint32_t>(positions.size() - 1));
    }
  }
  DrawCall d;
  d.positions = positions;
  d.normals = normals;
  d.indices = indices;
  d.clipFromObject = slantedPerspective();
  d.primitiveBase = 100;
  d.state.shading = Shading::Lambert;
  d.state.color = {0.9f, 0.7f, 0.5f, 1.0f};
  d.state.lightDirection = {0.3f, 0.5f, 0.8f};
  const int width = 256, height = 192;
  const Viewport vp = makeViewport(width, height);
  const TileGrid grid = makeTileGrid(64, width, height);
  const size_t n = positions.size(), tiles = size_t(grid.tilesX) * grid.tilesY;
  TransformedVertices tv;
  tv.clip.resize(n);
  tv.outcodes.resize(n);
  tv.projected.resize(n);
  kernels(Isa::Scalar).transformVertices(d, vp, 0, n, tv);
  ClipOutput clipped;
  std::vector<TriangleSetup> setups;
  ChunkBins bins;
  bins.reset(tiles);
  ClipSetupCounts counts;
  kernels(Isa::Scalar)
      .clipSetupTriangles(d, tv, vp, 0, static_cast<uint32_t>(indices.size() / 3), grid, clipped,
                          setups, bins, counts);
  bins.sortByTile();
  ShadeInputs in{};
  in.state = &d.state;
  in.normals = normals.data();
  in.hasNormals = true;
  in.light = glm::normalize(d.state.lightDirection);
  REQUIRE(isCommonState(d.state, in));
  for (Isa isa : supportedIsas()) {
    CAPTURE(toString(isa));
    auto draw = [&](RasterizeBinFn kernel, uint64_t& written) {
      Framebuffer fb(width, height);
      fb.clear();
      written = 0;
      for (size_t tile = 0; tile < tiles; ++tile) {
        const int tx = static_cast<int>(tile % grid.tilesX);
        const int ty = static_cast<int>(tile / grid.tilesX);
        const TileRect rect{tx * 64, ty * 64, std::min(width, tx * 64 + 64),
                            std::min(height, ty * 64 + 64)};
        written += kernel(setups.data(), bins.tile(tile), d, in, rect, fb);
      }
      return fb;
    };
    uint64_t writtenCommon = 0, writtenAny = 0;
    const Framebuffer common = draw(kernels(isa).rasterizeBin, writtenCommon);
    const Framebuffer any = draw(kernels(isa).rasterizeBinAnyState, writtenAny);
    REQUIRE(writtenCommon == writtenAny);
    REQUIRE(writtenAny > 20000); // most of the image, some pixels written more than once
    size_t covered = 0;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        CAPTURE(x, y);
        REQUIRE(common.color(x, y) == any.color(x, y));
        REQUIRE(std::bit_cast<uint32_t>(common.depth(x, y)) ==
                std::bit_cast<uint32_t>(any.depth(x, y)));
        REQUIRE(common.primitive(x, y) == any.primitive(x, y));
        covered += any.primitive(x, y) != kNoPrimitive;
      }
    REQUIRE(covered > size_t(width) * height / 4);
  }
}
