// A parallel loop whose items stay on the same thread from frame to frame (pipeline.cpp's
// vertex and setup stages).
#pragma once

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

namespace raster::detail {

// Runs body(i) for every i in [0, n) (n below 2^32), each exactly once, on the threads of the
// current task arena, `threads` of them at most (body(i) on the calling thread, in order, for one).
// The range is cut into one contiguous share per thread; the thread in the arena's slot s works
// through share s from its front, and a thread whose share is done takes the others' remaining
// items from their far ends, one at a time. Frame after frame, then, a thread transforms the same
// vertices and sets up the same triangles, mostly those whose vertices it transformed itself,
// with their data in its own cache, while the load still balances. With the items handed out by
// TBB's own stealing, which thread ran which changed from frame to frame: on the paper's scene at
// 2 threads the vertex stage's tasks took 37 % longer in all than on one thread, and setup's 12 %
// (docs/benchmarks.md, the eighth sitting). Which thread runs an item never changes what it
// computes: each item writes only its own part of the output.
template <class Body>
void forEachAffine(size_t n, int threads, Body&& body) {
  assert(n <= 0xFFFFFFFFu);
  const size_t shares = std::min<size_t>(static_cast<size_t>(std::max(threads, 1)), n);
  if (shares <= 1) {
    for (size_t i = 0; i < n; ++i)
      body(i);
    return;
  }
  // Share s's items not yet taken, [front, back), as back << 32 | front.
  auto pack = [](uint64_t front, uint64_t back) { return back << 32 | front; };
  std::vector<std::atomic<uint64_t>> left(shares);
  for (size_t s = 0; s < shares; ++s)
    left[s].store(pack(s * n / shares, (s + 1) * n / shares), std::memory_order_relaxed);
  // Takes share s's first (fromFront) or last item not yet taken, if it has one.
  auto take = [&](size_t s, bool fromFront, size_t& i) {
    uint64_t v = left[s].load(std::memory_order_relaxed);
    for (;;) {
      const uint64_t front = v & 0xFFFFFFFFu, back = v >> 32;
      if (front >= back)
        return false;
      const uint64_t next = fromFront ? pack(front + 1, back) : pack(front, back - 1);
      if (left[s].compare_exchange_weak(v, next, std::memory_order_relaxed)) {
        i = static_cast<size_t>(fromFront ? front : back - 1);
        return true;
      }
    }
  };
  tbb::parallel_for(
      size_t(0), shares,
      [&](size_t) {
        const int slot = tbb::this_task_arena::current_thread_index();
        const size_t own = static_cast<size_t>(std::max(slot, 0)) % shares;
        size_t i = 0;
        while (take(own, true, i))
          body(i);
        for (size_t k = 1; k < shares; ++k)
          while (take((own + k) % shares, false, i))
            body(i);
      },
      tbb::static_partitioner());
}

} // namespace raster::detail
