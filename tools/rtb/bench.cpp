#include <cstdlib>
#include <fstream>

#include <bench/harness.h>
#include <fmt/format.h>
#include <rtb/bench.h>
#include <rtb/outputs.h>

namespace rtb {

std::string runBench(const BenchRequest& req) {
  std::vector<bench::Group> groups = req.sweep == "amdahl"     ? std::vector<bench::Group>{}
                                     : req.sweep == "full"     ? bench::fullSweep()
                                     : req.sweep == "headline" ? bench::headlineSweep()
                                     : req.sweep == "adaptive" ? bench::adaptiveSweep()
                                                               : bench::quickSweep();
  groups = bench::shard(groups, req.shardIndex, req.shardCount);
  bench::Options o;
  if (req.frames > 0)
    o.frames = req.frames;
  if (req.warmup >= 0)
    o.warmup = req.warmup;
  if (req.leadIn >= 0)
    o.leadIn = req.leadIn;
  if (req.leadInMs >= 0)
    o.leadInMs = req.leadInMs;
  o.maxTriangles = req.maxTriangles;
  o.progress = req.progress;
  if (const char* p = std::getenv("RTB_BENCH_PAUSE_MS"))
    o.pauseMs = std::atoi(p);
  checkOutputDirectory(req.outDir); // before the sweep, not after it
  if (req.sweep == "amdahl") {
    nlohmann::ordered_json j = bench::machine();
    j["frames"] = o.frames;
    j["warmup"] = o.warmup;
    j["lead_in"] = o.leadIn;
    j["lead_in_ms"] = o.leadInMs;
    j["max_triangles"] = o.maxTriangles;
    j["groups"] = nlohmann::ordered_json::array();
    std::string text = "rtb bench --amdahl: where more cores stop helping (docs/benchmarks.md)";
    const nlohmann::ordered_json& ns = j["core_to_core_ns"];
    text += ns.is_number()
                ? fmt::format("\nthe first two cores hand each other a cache line in {:.0f} "
                              "ns, one way (tens: they share a cache; hundreds: they do not)",
                              ns.get<double>())
                : std::string("\nthe time two cores take to hand each other a cache line: "
                              "not measured here");
    for (const bench::Group& g : bench::amdahlGroups()) {
      const bench::Amdahl a = bench::amdahl(g, o);
      j["groups"].push_back(a.json());
      text.append("\n").append(a.text());
    }
    Outputs out(req.outDir);
    std::ofstream(out.temp("amdahl.json")) << j.dump(2) << "\n";
    out.commit();
    return text + fmt::format("\nwrote {}/amdahl.json", req.outDir);
  }
  const nlohmann::ordered_json machine = bench::machine();
  const std::vector<bench::Row> rows = bench::run(groups, o);

  const std::string csvName = req.shardCount > 1
                                  ? fmt::format("bench_{}of{}.csv", req.shardIndex, req.shardCount)
                                  : "bench.csv";
  Outputs out(req.outDir);
  {
    std::ofstream csv(out.temp(csvName));
    csv << bench::csvHeader() << "\n";
    for (const bench::Row& r : rows)
      csv << bench::csvLine(r) << "\n";
    nlohmann::ordered_json j = machine;
    j["sweep"] = req.sweep;
    j["shard"] = {req.shardIndex, req.shardCount};
    j["frames"] = o.frames;
    j["warmup"] = o.warmup;
    j["lead_in"] = o.leadIn;
    j["lead_in_ms"] = o.leadInMs;
    j["pause_ms"] = o.pauseMs;
    j["max_triangles"] = o.maxTriangles;
    j["rows"] = rows.size();
    std::ofstream(out.temp("machine.json")) << j.dump(2) << "\n";
  }
  out.commit();
  std::string text = fmt::format(
      "rtb bench: {} sweep{}, {} rows; wrote {}/{} and machine.json", req.sweep,
      req.shardCount > 1 ? fmt::format(" (shard {}/{})", req.shardIndex, req.shardCount) : "",
      rows.size(), req.outDir, csvName);
  const bench::Headline h = bench::headline(rows);
  if (h.found)
    text.append("\n").append(h.text());
  return text;
}

} // namespace rtb
