// rtb crosscheck, run as a user runs it: the default frame against both oracles, the
// report, the exit codes and bad input.
#include <algorithm>
#include <filesystem>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "test_util.h"

namespace fs = std::filesystem;
using testutil::rtb;
using testutil::Scratch;
using testutil::slurp;

TEST_CASE("rtb crosscheck with no arguments checks the default scene against both oracles",
          "[tools][crosscheck]") {
  Scratch s;
  // The default output folder is out/crosscheck, relative to where it runs.
  const testutil::Run r = rtb("crosscheck --out \"" + (s.dir / "cc").string() + "\"");
  INFO(r.out << r.err);
  REQUIRE(r.exitCode == 0);
  CHECK_THAT(r.out, Catch::Contains("rtb crosscheck: pass"));
  for (const char* f :
       {"ours.png", "embree.png", "gl.png", "diff_embree.png", "diff_gl.png", "crosscheck.json"})
    CHECK(fs::exists(s.dir / "cc" / f));
  const nlohmann::json j = nlohmann::json::parse(slurp(s.dir / "cc" / "crosscheck.json"));
  CHECK(j.at("ok") == true);
  CHECK(j.at("size") == nlohmann::json::array({1024, 768}));
  CHECK(j.at("keystone_mode") == "exact");
  CHECK(j.at("triangles").get<uint64_t>() > 124000);
  for (const char* o : {"embree", "gl"}) {
    const nlohmann::json& c = j.at("oracles").at(o);
    CHECK(c.at("full_mismatches") == 0);
    CHECK(c.at("none_mismatches") == 0);
    CHECK(c.at("pixels_compared").get<size_t>() > 700000);
    CHECK(c.at("depth").at("max_error").get<double>() <=
          c.at("depth").at("bound_at_max").get<double>());
    CHECK(c.at("ok") == true);
  }
  CHECK_THAT(j.at("oracles").at("gl").at("gl_renderer").get<std::string>(),
             Catch::Contains("llvmpipe"));
  CHECK_THAT(j.at("oracles").at("gl").at("gl_version").get<std::string>(), Catch::Contains("Mesa"));
}

TEST_CASE("rtb crosscheck options: --json --against --gl-driver --mesh --size",
          "[tools][crosscheck]") {
  Scratch s;
  const std::string out = " --out \"" + (s.dir / "cc").string() + "\"";
  const testutil::Run r = rtb("crosscheck --json --against embree --size 320x240" + out);
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j.at("oracles").contains("embree"));
  CHECK_FALSE(j.at("oracles").contains("gl"));
  CHECK(j.at("size") == nlohmann::json::array({320, 240}));

  const std::string mesh = s.write("tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                              "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const testutil::Run m =
      rtb("crosscheck --json --against gl --gl-driver softpipe --size 160x120 --mesh \"" + mesh +
          "\"" + out);
  INFO(m.err);
  REQUIRE(m.exitCode == 0);
  const nlohmann::json k = nlohmann::json::parse(m.out);
  CHECK_THAT(k.at("oracles").at("gl").at("gl_renderer").get<std::string>(),
             Catch::Contains("softpipe"));
  CHECK(k.at("oracles").at("gl").at("full").get<size_t>() > 1000);

  // softpipe on the default scene.
  const testutil::Run d =
      rtb("crosscheck --json --against gl --gl-driver softpipe --size 192x144" + out);
  INFO(d.err);
  REQUIRE(d.exitCode == 0);
  const nlohmann::json e = nlohmann::json::parse(d.out);
  CHECK_THAT(e.at("oracles").at("gl").at("gl_renderer").get<std::string>(),
             Catch::Contains("softpipe"));
  CHECK(e.at("oracles").at("gl").at("ok") == true);
  CHECK(e.at("oracles").at("gl").at("full").get<size_t>() > 1000);
}

TEST_CASE("rtb crosscheck: bad input and a missing EGL device", "[tools][crosscheck]") {
  Scratch s;
  const fs::path out = s.dir / "cc";
  const std::string o = " --out \"" + out.string() + "\"";
  for (const std::string& args :
       {std::string("--against embree,vulkan"), std::string("--gl-driver swrast"),
        std::string("--site \"") + (s.dir / "missing.toml").string() + "\"",
        std::string("--mesh a.off --scene b.toml"), std::string("--size 0x10")}) {
    const testutil::Run r = rtb("crosscheck " + args + o);
    INFO(args << ": " << r.err);
    CHECK(r.exitCode == 2);
    CHECK(r.out.empty());
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
  }
  // No EGL vendor library: a clear message and a failure, never a silent skip.
  const testutil::Run r =
      rtb("crosscheck --against gl" + o, "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json");
  CHECK(r.exitCode == 1);
  CHECK_THAT(r.err, Catch::Contains("OpenGL oracle: no EGL device can be created"));
  CHECK_FALSE(fs::exists(out));
}
