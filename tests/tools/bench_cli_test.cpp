// rtb bench, run tiny so that the harness itself is tested: the CSV's columns and rows,
// the machine report, shards, and bad input. (No timing is asserted: performance is
// measured by the harness, never by tests.)
#include <algorithm>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "test_util.h"

namespace fs = std::filesystem;
using testutil::rtb;
using testutil::Scratch;
using testutil::slurp;

namespace {

std::vector<std::vector<std::string>> readCsv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(slurp(p));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    for (std::string c; std::getline(l, c, ',');)
      cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

const std::string kTiny =
    " --frames 1 --warmup 0 --lead-in-ms 0 --max-triangles 2000 --no-progress";

// rtb bench with a sweep's flag, tiny, into `out`.
testutil::Run tinyBench(const std::string& sweep, const fs::path& out) {
  return rtb("bench " + sweep + kTiny + " --out \"" + out.string() + "\"");
}

} // namespace

TEST_CASE("rtb bench --quick, tiny: the CSV and the machine report", "[tools][bench]") {
  Scratch s;
  const fs::path out = s.dir / "b";
  const testutil::Run r = tinyBench("--quick", out);
  INFO(r.out << r.err);
  REQUIRE(r.exitCode == 0);
  const auto rows = readCsv(out / "bench.csv");
  REQUIRE(rows.size() > 1);
  const std::vector<std::string> want = {
      "backend",  "scene",     "triangles", "width",  "height",     "threads",   "isa",
      "features", "ms_median", "ms_min",    "ms_max", "mtri_per_s", "mpix_per_s"};
  REQUIRE(rows[0].size() >= want.size());
  CHECK(std::equal(want.begin(), want.end(), rows[0].begin()));
  std::set<std::string> at1024; // backends measured at 1024 x 768
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto& c = rows[i];
    REQUIRE(c.size() == rows[0].size());
    CHECK(std::set<std::string>{"ours", "llvmpipe", "softpipe", "embree"}.count(c[0]) == 1);
    CHECK(std::stoull(c[2]) <= 2002); // capped (plus the table top)
    const double median = std::stod(c[8]), lo = std::stod(c[9]), hi = std::stod(c[10]);
    CHECK(lo <= median);
    CHECK(median <= hi);
    CHECK(lo > 0);
    if (c[3] == "1024" && c[4] == "768")
      at1024.insert(c[0]);
  }
  CHECK(at1024.count("ours") == 1);
  CHECK(at1024.count("llvmpipe") == 1);
  const nlohmann::json m = nlohmann::json::parse(slurp(out / "machine.json"));
  for (const char* k : {"cpu_model", "cores", "isas", "gl_renderer", "mesa_version",
                        "embree_version", "core_to_core_ns"})
    CHECK(m.contains(k));
  // A number where the process may run on two CPUs at least (null elsewhere, or where the
  // measurement ran out of time on a busy machine).
  if (m.at("cores").get<int>() < 2)
    CHECK(m.at("core_to_core_ns").is_null());
  if (!m.at("core_to_core_ns").is_null())
    CHECK(m.at("core_to_core_ns").get<double>() > 0);
  CHECK_THAT(m.at("gl_renderer").get<std::string>(), Catch::Contains("llvmpipe"));
  CHECK(m.at("rows").get<size_t>() == rows.size() - 1);
  CHECK(m.at("lead_in").get<int>() == 1);    // each timed frame right after an untimed one
  CHECK(m.at("lead_in_ms").get<int>() == 0); // as given (kTiny)
}

TEST_CASE("rtb bench --shard: the slices make the whole sweep", "[tools][bench]") {
  Scratch s;
  const fs::path out = s.dir / "b";
  std::multiset<std::string> sharded;
  for (int i = 0; i < 2; ++i) {
    const testutil::Run r = rtb("bench --quick" + kTiny + " --shard " + std::to_string(i) +
                                "/2 --out \"" + out.string() + "\"");
    INFO(r.err);
    REQUIRE(r.exitCode == 0);
    const auto rows = readCsv(out / ("bench_" + std::to_string(i) + "of2.csv"));
    REQUIRE(rows.size() > 1);
    for (size_t k = 1; k < rows.size(); ++k)
      sharded.insert(rows[k][0] + "," + rows[k][1] + "," + rows[k][3] + "x" + rows[k][4] + "," +
                     rows[k][5] + "," + rows[k][7] + "," + rows[k][13]);
  }
  const testutil::Run whole = tinyBench("--quick", out);
  REQUIRE(whole.exitCode == 0);
  std::multiset<std::string> all;
  const auto rows = readCsv(out / "bench.csv");
  for (size_t k = 1; k < rows.size(); ++k)
    all.insert(rows[k][0] + "," + rows[k][1] + "," + rows[k][3] + "x" + rows[k][4] + "," +
               rows[k][5] + "," + rows[k][7] + "," + rows[k][13]);
  CHECK(sharded == all);
}

TEST_CASE("rtb bench: bad options are bad input", "[tools][bench]") {
  Scratch s;
  const fs::path out = s.dir / "b";
  for (const std::string& args :
       {std::string("--shard 2/2"), std::string("--shard 1"), std::string("--quick --full"),
        std::string("--frames 0"), std::string("--lead-in -1"), std::string("--lead-in-ms -1"),
        std::string("--amdahl --shard 0/2"), std::string("--amdahl --full")}) {
    const testutil::Run r = rtb("bench " + args + " --out \"" + out.string() + "\"");
    INFO(args << ": " << r.err);
    CHECK(r.exitCode == 2);
    CHECK(r.out.empty());
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
  }
}

#ifndef RTB_SANITIZED // eight minutes under the sanitizers; its sweep runs bench --quick's code
TEST_CASE("rtb bench --adaptive, tiny: the linen's levels, textured and not, ours and llvmpipe",
          "[tools][bench]") {
  Scratch s;
  const fs::path out = s.dir / "b";
  const testutil::Run r = tinyBench("--adaptive", out);
  INFO(r.out << r.err);
  REQUIRE(r.exitCode == 0);
  const auto rows = readCsv(out / "bench.csv");
  std::set<std::string> features, backends;
  std::set<uint64_t> triangles;
  for (size_t i = 1; i < rows.size(); ++i) {
    features.insert(rows[i][7]);
    backends.insert(rows[i][0]);
    triangles.insert(std::stoull(rows[i][2]));
  }
  CHECK(features == std::set<std::string>{"photo", "lambert"});
  CHECK(backends == std::set<std::string>{"ours", "llvmpipe"});
  CHECK(triangles.size() >= 2); // the levels draw fewer triangles (capped: some coincide)
}
#endif

TEST_CASE("rtb bench --amdahl, tiny: each stage's tasks and the projection to more cores",
          "[tools][bench]") {
  Scratch s;
  const fs::path out = s.dir / "a";
  const testutil::Run r = tinyBench("--amdahl", out);
  INFO(r.out << r.err);
  REQUIRE(r.exitCode == 0);
  CHECK_THAT(r.out, Catch::Contains("projected ms:"));
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "amdahl.json"));
  // The headline, and the phantom at a million with every face drawn and back faces culled.
  REQUIRE(j.at("groups").size() == 3);
  CHECK(j.at("groups").at(2).at("features") == "lambert+cull");
  for (const nlohmann::json& g : j.at("groups")) {
    INFO(g.dump());
    REQUIRE(g.at("stages").size() == 3);
    // Profiled with 64-pixel tiles (as for 64 threads), 1024x768; drawn on 1 and 2 threads with
    // 128-pixel ones.
    CHECK(g.at("stages").at(2).at("tasks").get<size_t>() == 16 * 12);
    CHECK(g.at("profiled_tile_size") == 64);
    CHECK(g.at("tile_size_1_thread") == 128);
    CHECK(g.at("tile_size_2_threads") == 128);
    double serialPlusLargest = 0, previous = std::numeric_limits<double>::infinity();
    for (const nlohmann::json& st : g.at("stages"))
      serialPlusLargest += st.at("serial_ms").get<double>() + st.at("task_max_ms").get<double>();
    CHECK(g.at("limit_ms").get<double>() == Approx(serialPlusLargest));
    for (const char* p : {"1", "2", "4", "8", "16", "32", "64"}) {
      const double t = g.at("projected_ms").at(p).get<double>();
      CHECK(t <= previous); // more cores never slower, in the model
      CHECK(t >= g.at("limit_ms").get<double>() * (1 - 1e-12));
      previous = t;
    }
    CHECK(g.at("measured_2_threads_ms").get<double>() > 0);
    // The model again with each stage's tasks' sum as profiled on 2 threads, from 2 cores on.
    double shared2 = 0;
    for (const nlohmann::json& st : g.at("stages")) {
      const double sum2 = st.at("task_sum_2_threads_ms").get<double>();
      CHECK(sum2 > 0);
      shared2 +=
          st.at("serial_ms").get<double>() + std::max(sum2 / 2, st.at("task_max_ms").get<double>());
    }
    CHECK_FALSE(g.at("projected_shared_ms").contains("1"));
    CHECK(g.at("projected_shared_ms").at("2").get<double>() == Approx(shared2));
    previous = std::numeric_limits<double>::infinity();
    for (const char* p : {"2", "4", "8", "16", "32", "64"}) {
      const double t = g.at("projected_shared_ms").at(p).get<double>();
      CHECK(t <= previous);
      CHECK(t >= g.at("limit_ms").get<double>() * (1 - 1e-12));
      previous = t;
    }
  }
  CHECK_THAT(r.out, Catch::Contains("with the 2 threads' sums:"));
  // How long the first two CPUs take to hand each other a cache line, where it can be measured.
  const nlohmann::json& ns = j.at("core_to_core_ns");
  if (!ns.is_null()) {
    CHECK(ns.get<double>() > 1);
    CHECK(ns.get<double>() < 1e5);
  }
}
