// The benchmark harness's own measurements (bench/src/harness.cpp); the times themselves are the
// benchmark's, not a test's.
#include <chrono>
#include <optional>

#include <bench/harness.h>
#include <catch2/catch.hpp>
#include <pthread.h>
#include <sched.h>

namespace {

cpu_set_t callerCpus() {
  cpu_set_t s;
  CPU_ZERO(&s);
  REQUIRE(pthread_getaffinity_np(pthread_self(), sizeof s, &s) == 0);
  return s;
}

} // namespace

TEST_CASE("coreToCoreNs: a cache line's hand-over between two CPUs, the caller's CPUs untouched",
          "[bench]") {
  const cpu_set_t before = callerCpus();
  const auto t0 = std::chrono::steady_clock::now();
  const std::optional<double> ns = bench::coreToCoreNs();
  // It gives up after 100 ms; a busy machine may leave it nothing (nullopt), never a hang.
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));
  const cpu_set_t after = callerCpus();
  CHECK(CPU_EQUAL(&before, &after));
  if (CPU_COUNT(&before) < 2)
    CHECK_FALSE(ns.has_value());
  if (ns) { // no core hands a line over in under 5 ns
    CHECK(*ns > 5);
    CHECK(*ns < 1e5);
  }

  // On one CPU there is no second to hand the line to: the CPUs are the caller's, not the
  // machine's.
  cpu_set_t one;
  CPU_ZERO(&one);
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &before)) {
      CPU_SET(c, &one);
      break;
    }
  REQUIRE(pthread_setaffinity_np(pthread_self(), sizeof one, &one) == 0);
  const std::optional<double> single = bench::coreToCoreNs();
  REQUIRE(pthread_setaffinity_np(pthread_self(), sizeof before, &before) == 0);
  CHECK_FALSE(single.has_value());
}
