// A parallel loop whose items stay on the same thread from frame to frame (the stages of
// pipeline.cpp).
#pragma once

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

namespace raster::detail {

// A stage's items shared out between threads: share s is items[start[s]] .. items[start[s + 1]
// - 1], in the order its thread takes them (start has one entry more than there are shares).
struct Shares {
  std::vector<uint32_t> items;
  std::vector<size_t> start;
  size_t count() const { return start.size() - 1; }
};

// Items 0 .. n - 1 (n below 2^32) cut into min(threads, n) contiguous shares of (nearly) equal
// counts, at least one.
Shares evenShares(size_t n, int threads);

// Items 0 .. n - 1 cut into min(threads, n) contiguous shares of (nearly) equal load (item i's
// load[i]), each then ordered with its items of more than 1 / kHeavyShare of the share's load
// first, in the items' own order, and the rest after them, by load (the heavier first; with one
// share, in their order): the share's thread starts on its heavy items, and the others, taking
// from the far end, take the lightest, so that the stage ends on them. Not wholly by load: sorted
// so, a million triangles drew 2 % slower, their dense tiles no longer drawn next to the tiles
// they share vertices with (docs/benchmarks.md, the eighth sitting). The light ones by load: a
// tile below the threshold drawn last by its own thread had held the stage 50 us longer on one
// thread than on the other on the paper's scene (the ninth sitting).
inline constexpr uint64_t kHeavyShare = 16;
Shares loadShares(std::span<const uint64_t> load, int threads);

// Where to cut items 0 .. total - 1, taken in order, into k runs of equal time: cut[s] is where run
// s starts (cut[0] = 0, cut[k] = total), from the last frame's parts of them, which ended at
// ends[i] (rising, the last at total) and took ns[i], taken as spread evenly over their items;
// by count (s total / k) without them.
std::vector<uint64_t> cutsByTime(uint64_t total, size_t k, std::span<const uint64_t> ends,
                                 std::span<const uint64_t> ns);

// Runs body(item) for every item of the shares, each exactly once, on the threads of the current
// task arena (on the calling thread, in order, for one share). The thread in the arena's slot s
// works through share s from its front, and a thread whose share is done takes the others'
// remaining items from their far ends, one at a time. Frame after frame, then, a thread
// transforms the same vertices, sets up the same triangles (mostly those whose vertices it
// transformed) and draws the same tiles, with their data in its own cache, while the load still
// balances. With the items handed out by TBB's own stealing, which thread ran which changed from
// frame to frame: on the paper's scene at 2 threads the vertex stage's tasks took 37 % longer in
// all than on one thread, and setup's 12 % (docs/benchmarks.md, the eighth sitting). Which thread
// runs an item never changes what it computes: each item writes only its own part of the output.
template <class Body>
void forEachAffine(const Shares& shares, Body&& body) {
  const size_t k = shares.count();
  if (k <= 1) {
    for (uint32_t item : shares.items)
      body(size_t(item));
    return;
  }
  // Share s's items not yet taken, places [front, back) of shares.items, as back << 32 | front;
  // each share's on its own cache line, which its thread alone writes until the shares run out.
  assert(shares.items.size() <= 0xFFFFFFFFu);
  auto pack = [](uint64_t front, uint64_t back) { return back << 32 | front; };
  struct alignas(64) Left {
    std::atomic<uint64_t> places;
  };
  std::vector<Left> left(k);
  for (size_t s = 0; s < k; ++s)
    left[s].places.store(pack(shares.start[s], shares.start[s + 1]), std::memory_order_relaxed);
  // Takes share s's first (fromFront) or last item not yet taken, if it has one and the stage
  // has not been cancelled (an item threw: TBB passes the exception on once every task is done).
  auto take = [&](size_t s, bool fromFront, size_t& item) {
    if (tbb::is_current_task_group_canceling())
      return false;
    uint64_t v = left[s].places.load(std::memory_order_relaxed);
    for (;;) {
      const uint64_t front = v & 0xFFFFFFFFu, back = v >> 32;
      if (front >= back)
        return false;
      const uint64_t next = fromFront ? pack(front + 1, back) : pack(front, back - 1);
      if (left[s].places.compare_exchange_weak(v, next, std::memory_order_relaxed)) {
        item = shares.items[fromFront ? front : back - 1];
        return true;
      }
    }
  };
  tbb::parallel_for(
      size_t(0), k,
      [&](size_t) {
        const int slot = tbb::this_task_arena::current_thread_index();
        const size_t own = static_cast<size_t>(std::max(slot, 0)) % k;
        size_t item = 0;
        while (take(own, true, item))
          body(item);
        for (size_t j = 1; j < k; ++j)
          while (take((own + j) % k, false, item))
            body(item);
      },
      tbb::static_partitioner());
}

} // namespace raster::detail
