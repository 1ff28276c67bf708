// rtb bench: the benchmark sweeps (bench/harness.h), written as CSV and JSON.
#pragma once

#include <string>

namespace rtb {

struct BenchRequest {
  std::string sweep = "quick"; // "quick", "headline", "full", "adaptive" or "amdahl"
  std::string outDir = "out/bench";
  int frames = 0, warmup = -1, leadIn = -1, leadInMs = -1; // 0 / -1 ...: the sweep's defaults
  uint64_t maxTriangles = 0;
  int shardIndex = 0, shardCount = 1;
  bool progress = true;
};

// Runs the sweep; writes <outDir>/bench.csv (bench_<i>of<n>.csv for a shard) and
// machine.json; returns the lines for the terminal (the headline when measured). "amdahl":
// bench::amdahl on bench::amdahlGroups(), written to <outDir>/amdahl.json.
std::string runBench(const BenchRequest& request);

} // namespace rtb
