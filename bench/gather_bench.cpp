// gather_bench: what a SIMD gather and a scatter cost on this CPU, in a loop that does nothing
// else, against reading (or writing) the same lanes one by one through an array (what setup does
// for its outcodes and corner positions; docs/benchmarks.md, the fifth sitting).
//
//   build/release/bench/gather_bench [--reps N]
//
// On Highway's best target for the CPU: full vectors of 32-bit lanes, as many 32-bit lanes as a
// vector holds 64-bit ones (as setup's outcodes and positions), and full vectors of 64-bit lanes
// (as setup's depth and 1 / w), each lane read from a random place in a table of 16,384 entries
// (64 KiB, or 128 KiB of 64-bit ones: in the L1 or L2 cache, as a frame's vertices are); and full
// vectors of 32-bit lanes scattered to such places, against the same lanes stored one by one.
// Prints nanoseconds per vector, the median of 9 repetitions of N vectors each (default 2,000,000).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "gather_bench.cpp"
#include <hwy/foreach_target.h> // IWYU pragma: keep
#include <hwy/highway.h>

#ifndef GATHER_BENCH_ONCE
#define GATHER_BENCH_ONCE
namespace gather_bench {
struct Times {
  const char* target = "";
  size_t lanes32 = 0, lanes64 = 0; // setup's 32-bit lanes are as many as its 64-bit ones
  double gather32 = 0, byLane32 = 0, gatherHalf = 0, byLaneHalf = 0, gather64 = 0, byLane64 = 0,
         scatter32 = 0, storeByLane32 = 0; // ns per vector
};
inline constexpr size_t kTable = 16384; // entries
inline constexpr size_t kIndices = 4096;
} // namespace gather_bench
#endif

HWY_BEFORE_NAMESPACE();
namespace gather_bench::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <class F>
double nsPerVector(size_t vectors, F&& body) {
  const auto t0 = std::chrono::steady_clock::now();
  body();
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() /
         double(vectors);
}

// The lanes of d read from table at the indices, `vectors` vectors: gathered, then one by one into
// an array that is loaded (ns per vector). The sum goes to sink, so that no load is dropped.
template <class D, typename T = hn::TFromD<D>>
void timeReads(D d, const T* table, const uint32_t* indices, size_t vectors, size_t wrap,
               double& gathered, double& byLane, uint64_t& sink) {
  const hn::Rebind<int32_t, D> dn; // 32-bit indices, promoted for 64-bit lanes as setup does
  const hn::RebindToSigned<D> ds;
  // A constant, as in setup's inlined loops, so that the loop over the lanes is unrolled (on x86,
  // MaxLanes is the lane count).
  constexpr size_t N = hn::MaxLanes(D());
  HWY_ALIGN T lanes[N];
  auto sum = hn::Zero(d), sum2 = hn::Zero(d);
  gathered = nsPerVector(vectors, [&] {
    auto acc = hn::Zero(d);
    for (size_t v = 0, i = 0; v < vectors; ++v, i = i + N < wrap ? i + N : 0) {
      const auto index = hn::LoadU(dn, reinterpret_cast<const int32_t*>(indices + i));
      if constexpr (sizeof(T) == 8)
        acc = hn::Add(acc, hn::GatherIndex(d, table, hn::PromoteTo(ds, index)));
      else
        acc = hn::Add(acc, hn::GatherIndex(d, table, index));
    }
    sum = acc;
  });
  byLane = nsPerVector(vectors, [&] {
    auto acc = hn::Zero(d);
    for (size_t v = 0, i = 0; v < vectors; ++v, i = i + N < wrap ? i + N : 0) {
      for (size_t l = 0; l < N; ++l)
        lanes[l] = table[indices[i + l]];
      acc = hn::Add(acc, hn::Load(d, lanes));
    }
    sum2 = acc;
  });
  sink += static_cast<uint64_t>(hn::GetLane(sum)) + static_cast<uint64_t>(hn::GetLane(sum2));
}

// One repetition of each kind, `vectors` vectors each.
Times measure(uint32_t* table32, const uint64_t* table64, const uint32_t* indices, size_t vectors,
              uint64_t& sink) {
  const hn::ScalableTag<uint32_t> du;
  const hn::RebindToSigned<decltype(du)> di;
  const hn::ScalableTag<uint64_t> dq;
  const hn::Rebind<uint32_t, decltype(dq)> dh; // 32-bit lanes as many as 64-bit ones, as setup's
  constexpr size_t N = hn::MaxLanes(decltype(du)()), M = hn::MaxLanes(decltype(dq)());
  Times t;
  t.target = hwy::TargetName(HWY_TARGET);
  t.lanes32 = N;
  t.lanes64 = M;
  const size_t wrap = kIndices - std::max(N, M);
  timeReads(du, table32, indices, vectors, wrap, t.gather32, t.byLane32, sink);
  timeReads(dh, table32, indices, vectors, wrap, t.gatherHalf, t.byLaneHalf, sink);
  timeReads(dq, table64, indices, vectors, wrap, t.gather64, t.byLane64, sink);
  HWY_ALIGN uint32_t lanes[N];
  t.scatter32 = nsPerVector(vectors, [&] {
    for (size_t v = 0, i = 0; v < vectors; ++v, i = i + N < wrap ? i + N : 0)
      hn::ScatterIndex(hn::Set(du, static_cast<uint32_t>(v)), du, table32,
                       hn::BitCast(di, hn::LoadU(du, indices + i)));
  });
  t.storeByLane32 = nsPerVector(vectors, [&] {
    for (size_t v = 0, i = 0; v < vectors; ++v, i = i + N < wrap ? i + N : 0) {
      hn::Store(hn::Set(du, static_cast<uint32_t>(v)), du, lanes);
      for (size_t l = 0; l < N; ++l)
        table32[indices[i + l]] = lanes[l];
    }
  });
  sink += table32[indices[0]];
  return t;
}

} // namespace gather_bench::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace gather_bench {
HWY_EXPORT(measure);
} // namespace gather_bench

int main(int argc, char** argv) {
  size_t vectors = 2000000;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    char* end = nullptr;
    if (a == "--reps") {
      if (i + 1 == argc) {
        std::fprintf(stderr, "gather_bench: --reps: needs a count\n");
        return 2;
      }
      const long long n = std::strtoll(argv[++i], &end, 10);
      if (*end != '\0' || n < 1 || n > 1000000000) {
        std::fprintf(stderr, "gather_bench: --reps: not a count from 1 to 1e9: %s\n", argv[i]);
        return 2;
      }
      vectors = static_cast<size_t>(n);
    } else {
      std::fprintf(stderr, "gather_bench: unknown argument %s (usage: gather_bench [--reps N])\n",
                   a.c_str());
      return 2;
    }
  }
  using namespace gather_bench;
  std::vector<uint32_t> table32(kTable), indices(kIndices);
  std::vector<uint64_t> table64(kTable);
  std::mt19937 rng(12345);
  for (size_t k = 0; k < kTable; ++k) {
    table32[k] = static_cast<uint32_t>(rng());
    table64[k] = (uint64_t(rng()) << 32) | rng();
  }
  for (uint32_t& i : indices)
    i = static_cast<uint32_t>(rng() % kTable);
  std::vector<Times> runs;
  uint64_t sink = 0;
  for (int r = 0; r < 9; ++r)
    runs.push_back(HWY_DYNAMIC_DISPATCH(measure)(table32.data(), table64.data(), indices.data(),
                                                 vectors, sink));
  auto median = [&](double Times::*field) {
    std::vector<double> v;
    for (const Times& t : runs)
      v.push_back(t.*field);
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const Times& t = runs.front();
  std::printf(
      "gather_bench: %s, ns per vector (median of %zu runs of %zu vectors; checksum %llu)\n",
      t.target, runs.size(), vectors, static_cast<unsigned long long>(sink % 1000));
  auto reads = [&](size_t lanes, int bits, double Times::*gathered, double Times::*byLane) {
    std::printf("  %2zu lanes of %d bits: gathered %6.2f, read lane by lane %6.2f\n", lanes, bits,
                median(gathered), median(byLane));
  };
  reads(t.lanes32, 32, &Times::gather32, &Times::byLane32);
  reads(t.lanes64, 32, &Times::gatherHalf, &Times::byLaneHalf);
  reads(t.lanes64, 64, &Times::gather64, &Times::byLane64);
  std::printf("  %2zu lanes of 32 bits: scattered %6.2f, written lane by lane %6.2f\n", t.lanes32,
              median(&Times::scatter32), median(&Times::storeByLane32));
  return 0;
}
#endif
