// Shares for forEachAffine (affine.h).
#include "affine.h"

#include <algorithm>
#include <numeric>

namespace raster::detail {

namespace {

size_t shareCount(size_t n, int threads) {
  return std::max<size_t>(1, std::min<size_t>(static_cast<size_t>(std::max(threads, 1)), n));
}

} // namespace

Shares evenShares(size_t n, int threads) {
  const size_t k = shareCount(n, threads);
  Shares sh;
  sh.items.resize(n);
  std::iota(sh.items.begin(), sh.items.end(), 0u);
  for (size_t s = 0; s <= k; ++s)
    sh.start.push_back(s * n / k);
  return sh;
}

Shares loadShares(std::span<const uint64_t> load, int threads) {
  const size_t n = load.size();
  const uint64_t total = std::accumulate(load.begin(), load.end(), uint64_t(0));
  if (total == 0)
    return evenShares(n, threads);
  const size_t k = shareCount(n, threads);
  Shares sh;
  sh.items.resize(n);
  std::iota(sh.items.begin(), sh.items.end(), 0u);
  // Share s starts at the first item whose middle is past s / k of the load: 2 (load before it)
  // + its load > 2 s total / k.
  sh.start.push_back(0);
  uint64_t before = 0;
  size_t s = 1;
  for (size_t i = 0; i < n; ++i) {
    for (; s < k && (2 * before + load[i]) * k > 2 * s * total; ++s)
      sh.start.push_back(i);
    before += load[i];
  }
  for (; s <= k; ++s)
    sh.start.push_back(n);
  for (size_t j = 0; j < k; ++j) {
    const auto first = static_cast<std::ptrdiff_t>(sh.start[j]);
    const auto last = static_cast<std::ptrdiff_t>(sh.start[j + 1]);
    const uint64_t shareLoad =
        std::accumulate(load.begin() + first, load.begin() + last, uint64_t(0));
    const auto light =
        std::stable_partition(sh.items.begin() + first, sh.items.begin() + last,
                              [&](uint32_t i) { return load[i] * kHeavyShare > shareLoad; });
    if (k > 1) // the others take from the far end: the lightest last
      std::stable_sort(light, sh.items.begin() + last,
                       [&](uint32_t a, uint32_t b) { return load[a] > load[b]; });
  }
  return sh;
}

std::vector<uint64_t> cutsByTime(uint64_t total, size_t k, std::span<const uint64_t> ends,
                                 std::span<const uint64_t> ns) {
  assert(k > 0 && ends.size() == ns.size());
  std::vector<uint64_t> cut(k + 1);
  for (size_t s = 0; s <= k; ++s)
    cut[s] = s * total / k;
  const double sum = std::accumulate(ns.begin(), ns.end(), 0.0);
  if (ns.empty() || ends.back() != total || sum <= 0)
    return cut;
  double before = 0; // the time of the parts before part i, which starts at begin
  size_t i = 0;
  uint64_t begin = 0;
  for (size_t s = 1; s < k; ++s) {
    const double target = sum * double(s) / double(k);
    while (i + 1 < ns.size() && before + double(ns[i]) < target) {
      before += double(ns[i]);
      begin = ends[i++];
    }
    const double within = ns[i] > 0 ? std::clamp((target - before) / double(ns[i]), 0.0, 1.0) : 0;
    cut[s] = std::clamp(begin + static_cast<uint64_t>(within * double(ends[i] - begin)), cut[s - 1],
                        total);
  }
  return cut;
}

} // namespace raster::detail
