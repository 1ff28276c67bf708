// gather_bench: what a SIMD gather costs on this CPU, against reading the same lanes one by one
// into an array and loading it as a vector (what setup does for its outcodes and corner
// positions; docs/benchmarks.md, the fifth sitting).
//
//   build/release/bench/gather_bench [--reps N]
//
// On Highway's best target for the CPU: full vectors of 32-bit lanes, as many 32-bit lanes as a
// vector holds 64-bit ones (as setup's outcodes and positions), and full vectors of 64-bit lanes
// (as setup's depth and 1 / w), each lane read from a random place in a 64 KiB table (in the L1 or
// L2 cache, as a frame's vertices are); and full vectors of 32-bit lanes scattered to such places,
// against the same lanes stored one by one. Prints nanoseconds per vector, the median of 9
// repetitions of N vectors each (default 2,000,000).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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
  size_t lanes32 = 0, lanesHalf = 0, lanes64 = 0;
  double gather32 = 0, byLane32 = 0, gatherHalf = 0, byLaneHalf = 0, gather64 = 0, byLane64 = 0,
         scatter32 = 0, storeByLane32 = 0; // ns per vector
};
inline constexpr size_t kTable = 16384; // entries of 4 bytes (or 8: 128 KiB for 64-bit lanes)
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

// One repetition of each kind, `vectors` vectors each; the sums are returned so that no load is
// dropped.
Times measure(uint32_t* table32, const uint64_t* table64, const uint32_t* indices, size_t vectors,
              uint64_t& sink) {
  const hn::ScalableTag<uint32_t> du;
  const hn::RebindToSigned<decltype(du)> di;
  const hn::ScalableTag<uint64_t> dq;
  const hn::RebindToSigned<decltype(dq)> dl;
  const hn::Rebind<int32_t, decltype(dq)> dn;  // 32-bit indices, promoted as setup promotes them
  const hn::Rebind<uint32_t, decltype(dq)> dh; // 32-bit lanes as many as 64-bit ones, as setup's
  const size_t N = hn::Lanes(du), M = hn::Lanes(dq);
  Times t;
  t.target = hwy::TargetName(HWY_TARGET);
  t.lanes32 = N;
  t.lanesHalf = M;
  t.lanes64 = M;
  HWY_ALIGN uint32_t lanes32[HWY_MAX_BYTES / 4];
  HWY_ALIGN uint64_t lanes64[HWY_MAX_BYTES / 8];
  auto sum32 = hn::Zero(du);
  auto sumHalf = hn::Zero(dh);
  auto sum64 = hn::Zero(dq);
  const size_t wrap = kIndices - std::max(N, M);
  t.gather32 = nsPerVector(vectors, [&] {
    for (size_t v = 0, i = 0; v < vectors; ++v, i = (i + N) % wrap)
      sum32 =
          hn::Add(sum32, hn::GatherIndex(du, table32, hn::BitCast(di, hn::LoadU(du, indices + i))));
  });
  t.byLane32 = nsPerVector(vectors, [&] {
    for (size_t v = 0, i = 0; v < vectors; ++v, i = (i + N) % wrap) {
      for (size_t l = 0; l < N; ++l)
        lanes32[l] = table32[indices[i + l]];
      sum32 = hn::Add(sum32, hn::Load(du, lanes32));
    }
  });
  t.gatherHalf = nsPerVector(vectors, [&] {
    for (size_t v = 0, i = 0; v < vectors; ++v, i = (i + M) % wrap)
      sumHalf = hn::Add(
          sumHalf, hn::GatherIndex(dh, table32,
                                   hn::LoadU(dn, reinterpret_cast<const int32_t*>(indices + i))));
  });
  t.byLaneHalf = nsPerVector(vectors, [&] {
    for (size_t v = 0, i = 0; v < vectors; ++v, i = (i + M) % wrap) {
      for (size_t l = 0; l < M; ++l)
        lanes32[l] = table32[indices[i + l]];
      sumHalf = hn::Add(sumHalf, hn::Load(dh, lanes32));
    }
  });
  t.gather64 = nsPerVector(vectors, [&] {
    for (size_t v = 0, i = 0; v < vectors; ++v, i = (i + M) % wrap) {
      const auto index = hn::LoadU(dn, reinterpret_cast<const int32_t*>(indices + i));
      sum64 = hn::Add(sum64, hn::GatherIndex(dq, table64, hn::PromoteTo(dl, index)));
    }
  });
  t.byLane64 = nsPerVector(vectors, [&] {
    for (size_t v = 0, i = 0; v < vectors; ++v, i = (i + M) % wrap) {
      for (size_t l = 0; l < M; ++l)
        lanes64[l] = table64[indices[i + l]];
      sum64 = hn::Add(sum64, hn::Load(dq, lanes64));
    }
  });
  t.scatter32 = nsPerVector(vectors, [&] {
    for (size_t v = 0, i = 0; v < vectors; ++v, i = (i + N) % wrap)
      hn::ScatterIndex(hn::Set(du, static_cast<uint32_t>(v)), du, table32,
                       hn::BitCast(di, hn::LoadU(du, indices + i)));
  });
  t.storeByLane32 = nsPerVector(vectors, [&] {
    for (size_t v = 0, i = 0; v < vectors; ++v, i = (i + N) % wrap) {
      hn::Store(hn::Set(du, static_cast<uint32_t>(v)), du, lanes32);
      for (size_t l = 0; l < N; ++l)
        table32[indices[i + l]] = lanes32[l];
    }
  });
  sink += table32[indices[0]] + hn::GetLane(sum32) + hn::GetLane(sumHalf) + hn::GetLane(sum64);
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
    if (a == "--reps" && i + 1 < argc) {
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
  std::printf("  %2zu lanes of 32 bits: gathered %6.2f, read lane by lane %6.2f\n", t.lanes32,
              median(&Times::gather32), median(&Times::byLane32));
  std::printf("  %2zu lanes of 32 bits: gathered %6.2f, read lane by lane %6.2f\n", t.lanesHalf,
              median(&Times::gatherHalf), median(&Times::byLaneHalf));
  std::printf("  %2zu lanes of 64 bits: gathered %6.2f, read lane by lane %6.2f\n", t.lanes64,
              median(&Times::gather64), median(&Times::byLane64));
  std::printf("  %2zu lanes of 32 bits: scattered %6.2f, written lane by lane %6.2f\n", t.lanes32,
              median(&Times::scatter32), median(&Times::storeByLane32));
  return 0;
}
#endif
