// The pipeline: runs the stages over the draw calls with oneTBB.
//
// Work is split into chunks of fixed size, independent of the thread count, and the
// chunks' outputs are joined in chunk order, so every stage sees the triangles in
// submission order whatever the number of threads: the output is the same for all.
#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <numeric>
#include <stdexcept>
#include <string>

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <raster/pipeline.h>

#include "affine.h"
#include "stages.h"

namespace raster {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

constexpr uint32_t kTrianglesPerChunk = 4096, kLeastChunk = 512;
constexpr size_t kVerticesPerChunk = 4096;
// A tile's clear, as a load beside the records binned to it: about what drawing that many
// records of small triangles costs (a few microseconds).
constexpr uint64_t kClearLoad = 64;
// Clears the n pixels of the internal arrays from `first` on.
void fillPixels(Framebuffer& fb, size_t first, size_t n, const ClearValues& clear) {
  using detail::FramebufferAccess;
  std::fill_n(FramebufferAccess::color(fb) + first, n, clear.rgba);
  std::fill_n(FramebufferAccess::depth(fb) + first, n, clear.depth);
  std::fill_n(FramebufferAccess::prim(fb) + first, n, kNoPrimitive);
}

// Calls f(block) for every block of the tile, the padding beyond the target's edge included.
template <class F>
void forEachBlock(const Framebuffer& fb, const detail::TileGrid& grid, size_t tile, F&& f) {
  const int blocksPerTile = grid.tileSize / kBlockSize;
  const int tx = static_cast<int>(tile % grid.tilesX), ty = static_cast<int>(tile / grid.tilesX);
  for (int by = ty * blocksPerTile; by < std::min(fb.blocksY(), (ty + 1) * blocksPerTile); ++by)
    for (int bx = tx * blocksPerTile; bx < std::min(fb.blocksX(), (tx + 1) * blocksPerTile); ++bx)
      f(static_cast<size_t>(by) * fb.blocksX() + bx);
}

void validate(const DrawCall& d, size_t index) {
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument("draw call " + std::to_string(index) + ": " + why);
  };
  const size_t n = d.positions.size();
  if (d.indices.size() % 3 != 0)
    fail("the index count is not a multiple of 3");
  // Indices are checked by the clipper, the first stage to read them, in parallel.
  if (!d.normals.empty() && d.normals.size() != n)
    fail("normals must be empty or one per position");
  if (!d.colors.empty() && d.colors.size() != n)
    fail("colours must be empty or one per position");
  if (!d.uvs.empty() && d.uvs.size() != n)
    fail("texture coordinates must be empty or one per position");
  if (d.state.shading == Shading::Textured) {
    if (d.state.texture == nullptr || d.state.texture->levels.empty() ||
        d.state.texture->packed.empty())
      fail("textured shading needs a texture made by Texture::fromRgba8");
    if (d.uvs.empty())
      fail("textured shading needs texture coordinates");
  }
}

} // namespace

struct Rasterizer::Impl {
  tbb::task_arena arena;
  std::atomic<bool> busy{false}; // a draw() or clear() is running (asserted not to overlap)
  detail::Kernels kernel;
  std::vector<detail::TransformedVertices> vertices;
  // Per chunk of submitted triangles, in order: the clipper's triangles, its setups, and its
  // bins (indices into setupParts[chunk] by tile). The first activeChunks are this frame's; the
  // vectors only grow, so that a frame with fewer chunks than the last frees nothing that
  // the next would allocate again.
  std::vector<detail::ClipOutput> clipParts;
  std::vector<std::vector<detail::TriangleSetup>> setupParts;
  std::vector<detail::ChunkBins> bins;
  size_t activeChunks = 0;
  // The last frame's setup chunks: how many triangles it had in all, where each chunk ended among
  // them, and how long it took (nanoseconds), for the next frame's shares (clipSetupBin).
  struct ChunkTimes {
    uint64_t total = 0;
    std::vector<uint64_t> end, ns;
  } chunkTimes;
  bool profile = false; // RasterOptions::profile

  Impl(int threads, detail::Kernels k, bool prof) : arena(threads), kernel(k), profile(prof) {}

  // Times task i into taskMs[i] when profiling (taskMs is then sized to the tasks).
  template <class F>
  void task(std::vector<double>& taskMs, size_t i, F&& f) const {
    if (!profile) {
      f();
      return;
    }
    const auto t0 = Clock::now();
    f();
    taskMs[i] = msSince(t0);
  }
  // The stage's profile from its tasks' times and its loop's wall time.
  static void summarise(StageProfile& p, const std::vector<double>& taskMs, double loopMs) {
    p.tasks = taskMs.size();
    p.loopMs = loopMs;
    for (double t : taskMs) {
      p.taskSumMs += t;
      p.taskMaxMs = std::max(p.taskMaxMs, t);
    }
  }

  // Where the frame's submitted triangles are cut into one share of setup per thread: drawStart[d]
  // is where draw d's triangles start among all of them (drawStart.back() their total), and cut[s]
  // where share s starts (clipSetupBin).
  struct TriangleCuts {
    std::vector<uint64_t> drawStart, cut;
  };
  TriangleCuts triangleCuts(std::span<const DrawCall> draws) const;

  // The phases of a frame (drawImpl), each over every draw call, in parallel inside.
  void transformVertices(std::span<const DrawCall> draws, const detail::Viewport& vp,
                         const TriangleCuts& cuts, FrameStats& stats);
  void clipSetupBin(std::span<const DrawCall> draws, const detail::Viewport& vp,
                    const detail::TileGrid& grid, const TriangleCuts& cuts, FrameStats& stats);
  void rasterizeTiles(Framebuffer& fb, std::span<const DrawCall> draws,
                      const detail::TileGrid& grid, const ClearValues* clear, FrameStats& stats);
  // One tile: (clear ->) rasterise -> depth -> shade every triangle binned to it, in
  // submission order (`drawn`: some chunk binned a record to it); the blocks it clears are those
  // not already clean to the clear's values (`reuse`: the framebuffer's clean blocks hold them).
  // Returns the fragments written, and adds the blocks cleared to `cleared`.
  uint64_t rasterizeTile(Framebuffer& fb, std::span<const DrawCall> draws,
                         const detail::TileGrid& grid, size_t tile, bool drawn,
                         const ClearValues* clear, bool reuse, const std::vector<glm::vec3>& lights,
                         uint64_t& cleared) const;
};

namespace {

// Marks a Rasterizer busy for one call; asserts that no other call of it overlaps.
struct BusyScope {
  std::atomic<bool>& busy;
  explicit BusyScope(std::atomic<bool>& b) : busy(b) {
    [[maybe_unused]] const bool already = busy.exchange(true);
    assert(!already && "raster::Rasterizer: draw() or clear() called while another is running");
  }
  ~BusyScope() { busy.store(false); }
};

} // namespace

int autoTileSize(int width, int height, int threads) {
  auto tiles = [&](int size) {
    return int64_t((width + size - 1) / size) * ((height + size - 1) / size);
  };
  return tiles(128) >= int64_t(kTilesPerThread) * std::max(threads, 1) ? 128 : 64;
}

Rasterizer::Rasterizer(RasterOptions options) : options_(options) {
  if (!isaSupported(options.isa))
    throw std::invalid_argument("this CPU does not support ISA " +
                                std::string(toString(options.isa)));
  if (options.threads < 0 || options.threads > kMaxThreads)
    throw std::invalid_argument("threads must be within [0, " + std::to_string(kMaxThreads) + "]");
  if (options.tileSize != 0 && (options.tileSize < kBlockSize || options.tileSize > 256 ||
                                options.tileSize % kBlockSize != 0))
    throw std::invalid_argument("tile size must be 0 (chosen per frame) or a multiple of 8 in "
                                "[8, 256]");
  if (options_.threads == 0)
    options_.threads = tbb::info::default_concurrency();
  impl_ = std::make_unique<Impl>(options_.threads, detail::kernels(options.isa), options.profile);
}

Rasterizer::~Rasterizer() = default;
Rasterizer::Rasterizer(Rasterizer&&) noexcept = default;
Rasterizer& Rasterizer::operator=(Rasterizer&&) noexcept = default;

void Rasterizer::clear(Framebuffer& fb, uint32_t rgba, float depth) {
  const BusyScope scope(impl_->busy);
  const size_t rowPixels = static_cast<size_t>(fb.blocksX()) * kBlockPixels;
  impl_->arena.execute([&] {
    tbb::parallel_for(0, fb.blocksY(), [&](int by) {
      fillPixels(fb, static_cast<size_t>(by) * rowPixels, rowPixels, ClearValues{rgba, depth});
    });
  });
  detail::FramebufferAccess::setAllClean(fb, rgba, depth);
}

FrameStats Rasterizer::draw(Framebuffer& fb, std::span<const DrawCall> draws) {
  return drawImpl(fb, draws, nullptr);
}

FrameStats Rasterizer::draw(Framebuffer& fb, std::span<const DrawCall> draws,
                            const ClearValues& clearFirst) {
  return drawImpl(fb, draws, &clearFirst);
}

// A frame, tinyrenderer's loop in stages: transform every vertex; clip, set up and bin
// every triangle; then draw the tiles, each on one thread.
FrameStats Rasterizer::drawImpl(Framebuffer& fb, std::span<const DrawCall> draws,
                                const ClearValues* clear) {
  const BusyScope scope(impl_->busy);
  for (size_t i = 0; i < draws.size(); ++i)
    validate(draws[i], i); // before anything is drawn or cleared
  FrameStats stats;
  stats.isa = options_.isa;
  stats.threads = options_.threads;
  const detail::Viewport vp = detail::makeViewport(fb.width(), fb.height());
  stats.tileSize = options_.tileSize != 0 ? options_.tileSize
                                          : autoTileSize(fb.width(), fb.height(), options_.threads);
  const detail::TileGrid grid = detail::makeTileGrid(stats.tileSize, fb.width(), fb.height());
  Impl& m = *impl_;
  m.arena.execute([&] {
    auto t0 = Clock::now();
    const Impl::TriangleCuts cuts = m.triangleCuts(draws);
    m.transformVertices(draws, vp, cuts, stats); // object -> clip -> window, outcodes
    stats.ms.vertex = msSince(t0);
    t0 = Clock::now();
    m.clipSetupBin(draws, vp, grid, cuts, stats); // -> set-up records, binned by tile
    stats.ms.clipSetupBin = msSince(t0);
    t0 = Clock::now();
    m.rasterizeTiles(fb, draws, grid, clear, stats); // -> pixels
    stats.ms.rasterize = msSince(t0);
  });
  if (m.profile) {
    const double stageMs[] = {stats.ms.vertex, stats.ms.clipSetupBin, stats.ms.rasterize};
    for (size_t k = 0; k < 3; ++k)
      stats.profile[k].serialMs = std::max(0.0, stageMs[k] - stats.profile[k].loopMs);
  }
  return stats;
}

// The submitted triangles of every draw, one after the other, cut into one share per thread: of
// equal time by the last frame's chunks when it had as many triangles, else of equal counts (the
// triangles the user planes cut, far slower than the rest, crowd into a few chunks: by count, one
// share of the paper's scene took 40 to 65 us longer than the other at 2 threads).
Rasterizer::Impl::TriangleCuts
Rasterizer::Impl::triangleCuts(std::span<const DrawCall> draws) const {
  TriangleCuts c;
  c.drawStart.assign(draws.size() + 1, 0);
  for (size_t d = 0; d < draws.size(); ++d)
    c.drawStart[d + 1] = c.drawStart[d] + draws[d].indices.size() / 3;
  const uint64_t total = c.drawStart.back();
  const size_t k = std::max<size_t>(
      1, std::min<uint64_t>(static_cast<uint64_t>(arena.max_concurrency()), total));
  c.cut = k > 1 && chunkTimes.total == total
              ? detail::cutsByTime(total, k, chunkTimes.end, chunkTimes.ns)
              : detail::cutsByTime(total, k, {}, {});
  return c;
}

namespace {

// Where a draw's vertices are cut to follow a cut of its triangles at triangle t: one past the
// highest vertex that the last kCutWindow triangles before t use (at most the draw's vertex
// count; 0 when none of them has an index in range: the clipper reports those). Its vertices
// numbered in the order the triangles first use them (the phantom's are,
// scene::orderVerticesByFirstUse), those are the vertices the triangles before t use first; in
// another order a later cut can fall before an earlier one, which leaves a share empty (its
// thread then takes the others' chunks). Only where the work is cut, never what is computed.
constexpr uint64_t kCutWindow = 32;
size_t vertexCut(const DrawCall& d, uint64_t t) {
  const size_t n = d.positions.size();
  uint32_t most = 0;
  bool any = false;
  for (uint64_t i = 3 * (t - std::min(t, kCutWindow)); i < 3 * t; ++i)
    if (d.indices[i] < n) {
      most = std::max(most, d.indices[i]);
      any = true;
    }
  return any ? size_t(most) + 1 : 0;
}

} // namespace

void Rasterizer::Impl::transformVertices(std::span<const DrawCall> draws,
                                         const detail::Viewport& vp, const TriangleCuts& cuts,
                                         FrameStats& stats) {
  using namespace detail;
  vertices.resize(draws.size());
  struct VertexChunk {
    uint32_t draw;
    size_t first, last;
  };
  // Each thread transforms the vertices that its share of setup (cuts) uses first, so that setup
  // mostly reads vertices its own thread wrote, and the vertex stage writes lines its own thread
  // read last frame: share s's vertices run from where share s's triangles start. Chunks of
  // kVerticesPerChunk within a draw, cut where a share starts. With fewer triangles than threads
  // (fewer setup shares), the chunks are shared out by count instead.
  const size_t k = cuts.cut.size() - 1;
  const bool followSetup = k == static_cast<size_t>(arena.max_concurrency());
  std::vector<std::pair<size_t, size_t>> starts; // (draw, vertex) where shares 1 .. k - 1 start
  for (size_t sh = 1; followSetup && sh < k; ++sh) {
    size_t d = 0;
    while (d + 1 < draws.size() && cuts.drawStart[d + 1] <= cuts.cut[sh])
      ++d;
    starts.push_back({d, vertexCut(draws[d], cuts.cut[sh] - cuts.drawStart[d])});
  }
  std::vector<VertexChunk> vchunks;
  Shares shares;
  shares.start.push_back(0);
  size_t nextStart = 0;
  for (size_t di = 0; di < draws.size(); ++di) {
    const DrawCall& d = draws[di];
    TransformedVertices& tv = vertices[di];
    const size_t n = d.positions.size();
    tv.clip.resize(n);
    // Distances only for the planes up to the draw's last enabled one (none without user
    // planes); every one is written by transformVertices.
    tv.planeDistances.resize(n * static_cast<size_t>(userPlaneCount(d.clipPlaneMask)));
    tv.outcodes.resize(n);
    tv.projected.resize(n);
    for (size_t f = 0;;) {
      for (; nextStart < starts.size() && starts[nextStart] <= std::pair{di, f}; ++nextStart)
        shares.start.push_back(vchunks.size());
      if (f >= n)
        break;
      size_t last = std::min(n, f + kVerticesPerChunk);
      if (nextStart < starts.size() && starts[nextStart].first == di) // past f
        last = std::min(last, starts[nextStart].second);
      vchunks.push_back({static_cast<uint32_t>(di), f, last});
      f = last;
    }
    stats.submitted += d.indices.size() / 3;
  }
  if (followSetup) {
    while (shares.start.size() < k + 1)
      shares.start.push_back(vchunks.size());
    shares.items.resize(vchunks.size());
    std::iota(shares.items.begin(), shares.items.end(), 0u);
  } else {
    shares = evenShares(vchunks.size(), arena.max_concurrency());
  }
  // One parallel loop over the chunks of every draw.
  std::vector<double> taskMs(profile ? vchunks.size() : 0);
  const auto l0 = Clock::now();
  std::vector<uint32_t> chunkOr(vchunks.size());
  detail::forEachAffine(shares, [&](size_t c) {
    task(taskMs, c, [&] {
      const VertexChunk& ch = vchunks[c];
      chunkOr[c] =
          kernel.transformVertices(draws[ch.draw], vp, ch.first, ch.last, vertices[ch.draw]);
    });
  });
  for (TransformedVertices& tv : vertices)
    tv.outcodesOr = 0;
  for (size_t c = 0; c < vchunks.size(); ++c)
    vertices[vchunks[c].draw].outcodesOr |= chunkOr[c];
  if (profile)
    summarise(stats.profile[0], taskMs, msSince(l0));
}

// Clip, setup and bin, chunk by chunk of the submitted triangles, in one task each: one
// kernel clips and sets up the chunk's triangles in SIMD lanes (setup-inl.h), and each
// triangle is binned as it is set up, its record streamed to memory (stages.h):
// bins[chunk] lists indices into setupParts[chunk] by tile.
void Rasterizer::Impl::clipSetupBin(std::span<const DrawCall> draws, const detail::Viewport& vp,
                                    const detail::TileGrid& grid, const TriangleCuts& cuts,
                                    FrameStats& stats) {
  using namespace detail;
  struct Chunk {
    uint32_t draw, first, last;
  };
  // The shares (triangleCuts): each is cut into chunks within one draw, of kTrianglesPerChunk but
  // for the share's last ones (with more than one share), each half the triangles the share has
  // left, down to kLeastChunk (a rest below it joins the chunk before). Its thread works through
  // them from the front, and the others take from the back, so the stage ends on small chunks: with
  // chunks all of one size, the thread still at work when the other ran out went on for 40 to 54 us
  // on average (docs/benchmarks.md, the ninth sitting).
  const std::vector<uint64_t>& drawStart = cuts.drawStart;
  const std::vector<uint64_t>& cut = cuts.cut;
  const uint64_t total = drawStart.back();
  const size_t k = cut.size() - 1;
  std::vector<Chunk> chunks;
  Shares shares;
  shares.start.push_back(0);
  {
    uint32_t di = 0, at = 0; // the next triangle: draw di's triangle at
    for (size_t sh = 0; sh < k; ++sh) {
      uint64_t left = cut[sh + 1] - cut[sh]; // the share's triangles
      while (left > 0) {
        const uint32_t n = static_cast<uint32_t>(draws[di].indices.size() / 3);
        if (at == n) {
          ++di;
          at = 0;
          continue;
        }
        uint64_t size = kTrianglesPerChunk;
        if (k > 1) {
          size = std::clamp<uint64_t>(left / 2, kLeastChunk, kTrianglesPerChunk);
          if (left - std::min(size, left) < kLeastChunk) // no smaller piece after it
            size = left;
        }
        size = std::min<uint64_t>({size, left, n - at});
        chunks.push_back({di, at, at + static_cast<uint32_t>(size)});
        at += static_cast<uint32_t>(size);
        left -= size;
      }
      shares.start.push_back(chunks.size());
    }
  }
  shares.items.resize(chunks.size());
  std::iota(shares.items.begin(), shares.items.end(), 0u);
  const size_t nChunks = chunks.size();
  const size_t tiles = static_cast<size_t>(grid.tilesX) * grid.tilesY;
  activeChunks = nChunks;
  if (clipParts.size() < nChunks) {
    clipParts.resize(nChunks);
    setupParts.resize(nChunks);
    bins.resize(nChunks);
  }
  std::vector<ClipSetupCounts> chunkCounts(nChunks);
  std::vector<double> taskMs(profile ? nChunks : 0);
  const auto l0 = Clock::now();
  // This frame's chunks, where they end among all the draws' triangles, for the next frame's cuts.
  chunkTimes.total = total;
  chunkTimes.end.resize(nChunks);
  chunkTimes.ns.resize(nChunks);
  for (size_t c = 0; c < nChunks; ++c)
    chunkTimes.end[c] = drawStart[chunks[c].draw] + chunks[c].last;
  detail::forEachAffine(shares, [&](size_t c) {
    const auto t0 = Clock::now();
    task(taskMs, c, [&] {
      const Chunk& ch = chunks[c];
      ClipOutput& part = clipParts[c];
      part.clear();
      part.draw = ch.draw;
      ChunkBins& b = bins[c];
      b.reset(tiles);
      kernel.clipSetupTriangles(draws[ch.draw], vertices[ch.draw], vp, ch.first, ch.last, grid,
                                part, setupParts[c], b, chunkCounts[c]);
      b.sortByTile();
    });
    chunkTimes.ns[c] = static_cast<uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count());
  });
  if (profile)
    summarise(stats.profile[1], taskMs, msSince(l0));
  uint64_t culled = 0;
  for (size_t c = 0; c < nChunks; ++c) {
    stats.clipped += clipParts[c].needClipping;
    stats.afterClip += chunkCounts[c].afterClip;
    culled += chunkCounts[c].setup.culled;
  }
  stats.afterCull = stats.afterClip - culled;
}

void Rasterizer::Impl::rasterizeTiles(Framebuffer& fb, std::span<const DrawCall> draws,
                                      const detail::TileGrid& grid, const ClearValues* clear,
                                      FrameStats& stats) {
  const size_t tiles = static_cast<size_t>(grid.tilesX) * grid.tilesY;
  std::vector<uint64_t> written(tiles, 0);
  std::vector<glm::vec3> lights(draws.size()); // each draw's light, normalised once
  for (size_t di = 0; di < draws.size(); ++di) {
    const float l = glm::length(draws[di].state.lightDirection);
    lights[di] = l > 0.0f ? draws[di].state.lightDirection / l : glm::vec3(0.0f);
  }
  std::vector<double> taskMs(profile ? tiles : 0);
  const auto l0 = Clock::now();
  // A clear to the values the framebuffer's clean blocks already hold skips those blocks
  // (docs/raster.md, "Clean blocks").
  const bool reuse = clear && detail::FramebufferAccess::cleanAs(fb, clear->rgba, clear->depth);
  if (clear && !reuse) // the flags the tiles set mean the new values only once setClean says so
    detail::FramebufferAccess::forget(fb);
  const uint8_t* clean = detail::FramebufferAccess::clean(fb);
  std::vector<uint64_t> cleared(tiles, 0);
  // The tiles shared out by their loads (the records binned to them, and a clear's worth more
  // where the tile clears a block),
  // each thread's dense tiles first: the stage then ends on light tiles, which the threads share
  // out as they come free, not on one thread still drawing a dense one. On the paper's scene
  // four tiles of 128 pixels hold almost all of the mummy, 0.4 to 0.7 ms each on one core; taken
  // in the tiles' order, one thread finished the stage 35 to 90 us after the other at 2 threads
  // (docs/benchmarks.md, the eighth sitting).
  std::vector<uint64_t> records(tiles, 0), load(tiles, 0);
  for (size_t c = 0; c < activeChunks; ++c)
    for (size_t t = 0; t < tiles; ++t)
      records[t] += bins[c].tile(t).size();
  for (size_t t = 0; t < tiles; ++t) {
    bool clears = clear != nullptr;
    if (reuse) {
      clears = false;
      forEachBlock(fb, grid, t, [&](size_t b) { clears = clears || !clean[b]; });
    }
    load[t] = records[t] + (clears ? kClearLoad : 0);
  }
  detail::forEachAffine(detail::loadShares(load, arena.max_concurrency()), [&](size_t tile) {
    task(taskMs, tile, [&] {
      written[tile] = rasterizeTile(fb, draws, grid, tile, records[tile] > 0, clear, reuse, lights,
                                    cleared[tile]);
    });
  });
  if (profile)
    summarise(stats.profile[2], taskMs, msSince(l0));
  for (uint64_t w : written)
    stats.pixelsShaded += w;
  for (uint64_t b : cleared)
    stats.blocksCleared += b;
  if (clear) // every block now either holds the clear's values or is marked written
    detail::FramebufferAccess::setClean(fb, clear->rgba, clear->depth);
}

uint64_t Rasterizer::Impl::rasterizeTile(Framebuffer& fb, std::span<const DrawCall> draws,
                                         const detail::TileGrid& grid, size_t tile, bool drawn,
                                         const ClearValues* clear, bool reuse,
                                         const std::vector<glm::vec3>& lights,
                                         uint64_t& cleared) const {
  using namespace detail;
  const int tx = static_cast<int>(tile % grid.tilesX), ty = static_cast<int>(tile / grid.tilesX);
  const TileRect rect{tx * grid.tileSize, ty * grid.tileSize,
                      std::min(fb.width(), (tx + 1) * grid.tileSize),
                      std::min(fb.height(), (ty + 1) * grid.tileSize)};
  // The tile's blocks: cleared unless already clean to the clear's values, then marked clean
  // when no record is binned here (nothing will write them), or written when one is. Each tile
  // marks only its own blocks.
  uint8_t* clean = FramebufferAccess::clean(fb);
  if (clear || drawn)
    forEachBlock(fb, grid, tile, [&](size_t b) {
      if (clear && !(reuse && clean[b])) {
        fillPixels(fb, b * kBlockPixels, kBlockPixels, *clear);
        ++cleared;
      }
      clean[b] = !drawn;
    });
  if (!drawn)
    return 0;
  uint64_t written = 0;
  ShadeInputs in{};
  // The kernel asks for its bin's records kRecordsAhead ahead, within the bin. The first ones of
  // the tile's next non-empty bin are asked for here, as the bin before it starts, so that no bin
  // but the tile's first starts on records still in memory (setup streamed them there).
  size_t next = 0;
  auto prefetchNext = [&](size_t from) {
    for (next = from; next < activeChunks && bins[next].tile(tile).empty(); ++next) {
    }
    if (next == activeChunks)
      return;
    const std::span<const uint32_t> bin = bins[next].tile(tile);
    const TriangleSetup* setups = setupParts[next].data();
    for (size_t j = 0; j < std::min(bin.size(), kRecordsAhead); ++j) {
      const char* r = reinterpret_cast<const char*>(&setups[bin[j]]);
      for (size_t b = 0; b < sizeof(TriangleSetup); b += 64)
        hwy::Prefetch(r + b);
    }
  };
  prefetchNext(0);
  for (size_t c = next; c < activeChunks; c = next) {
    prefetchNext(c + 1);
    const std::span<const uint32_t> bin = bins[c].tile(tile);
    const TriangleSetup* setups = setupParts[c].data();
    const DrawCall& d = draws[clipParts[c].draw]; // one draw per chunk
    in.state = &d.state;
    in.hasColors = !d.colors.empty();
    in.hasNormals = !d.normals.empty();
    in.colors = d.colors.data();
    in.normals = d.normals.data();
    in.uvs = d.uvs.data();
    in.light = lights[clipParts[c].draw];
    written += kernel.rasterizeBin(setups, bin, d, in, rect, fb);
  }
  return written;
}

} // namespace raster
