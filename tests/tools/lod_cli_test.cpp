// rtb lod, --lod-triangles and --target-fps as a user runs them: the report, the level
// chosen, the cross-check of a re-projected scene, and bad input.
#include <filesystem>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <scene/photographs.h>

#include "test_util.h"

namespace fs = std::filesystem;
using testutil::rtb;
using testutil::Scratch;
using testutil::slurp;

TEST_CASE("rtb lod and --lod-triangles refuse bad input with one line, writing nothing",
          "[tools][lod]") {
  Scratch s;
  const std::string out = " --out \"" + (s.dir / "lod").string() + "\"";
  struct Case {
    std::string args, says;
  };
  std::string cams = scene::camerasToml(scene::photoCameras());
  cams.replace(cams.find("rect = [0"), 9, "rect = [700");
  const std::string camFile = s.write("cameras.toml", cams);
  const Case cases[] = {
      {"lod --target-fps 0" + out, "--target-fps 0: must be above 0"},
      {"lod --target-fps -5" + out, "--target-fps"},
      {"render --target-fps 0" + out, "--target-fps 0: must be above 0"},
      {"render --lod-triangles 50000" + out,
       "--lod-triangles 50000: 50000 is above the full linen's 39544 triangles"},
      {"render --lod-triangles 800 --target-fps 23" + out, "excludes"},
      {"lod --cameras \"" + camFile + "\"" + out, "view[0].rect: [700, 0, 448, 1024] does not fit"},
      {"lod --cameras \"" + (s.dir / "none.toml").string() + "\"" + out, "none.toml"},
  };
  for (const Case& c : cases) {
    const testutil::Run r = rtb(c.args);
    INFO(c.args << "\n" << r.err);
    CHECK(r.exitCode == 2);
    CHECK_THAT(r.err, Catch::Contains(c.says));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.out.empty());
    CHECK_FALSE(fs::exists(s.dir / "lod"));
  }
}

#ifndef RTB_SANITIZED // 19 levels timed six times each: minutes under the sanitizers, where the
                      // unit test of adaptOuterLayer (tests/scene/lod_test.cpp) runs instead
TEST_CASE("rtb render --target-fps prints the levels it tried and draws the one it chose",
          "[tools][lod]") {
  Scratch s;
  const testutil::Run r = rtb("render --target-fps 1000 --out \"" + (s.dir / "r").string() + "\"");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  CHECK_THAT(r.out, Catch::Contains("adaptive detail for 1000 Hz (within 0.80 ms), levels tried "
                                    "(linen triangles: ms): 39544:"));
  // No host draws the phantom in 0.8 ms: the smallest level, said so.
  CHECK_THAT(r.out, Catch::Contains("chose 790 (") && Catch::Contains("none meets it"));
  const nlohmann::json j = nlohmann::json::parse(slurp(s.dir / "r" / "frame.json"));
  for (const auto& m : j.at("meshes"))
    if (m.at("name") == "linen")
      CHECK(m.at("primitive_ids")[1].get<int64_t>() - m.at("primitive_ids")[0].get<int64_t>() ==
            789);
}
#endif

TEST_CASE("rtb crosscheck passes on the re-projected scene", "[tools][lod]") {
  Scratch s;
  const testutil::Run r =
      rtb("crosscheck --lod-triangles 8000 --out \"" + (s.dir / "cc").string() + "\"");
  INFO(r.out << r.err);
  REQUIRE(r.exitCode == 0);
  CHECK_THAT(r.out, Catch::Contains("rtb crosscheck: pass"));
}

#ifndef RTB_SANITIZED // a minute in the optimised build
TEST_CASE("rtb lod --json reports every level, the choice and the calibration", "[tools][lod]") {
  Scratch s;
  const testutil::Run r =
      rtb("lod --json --target-fps 23 --out \"" + (s.dir / "lod").string() + "\"");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j.at("target_fps") == 23.0);
  const auto& levels = j.at("levels");
  REQUIRE(levels.size() == 19);
  CHECK(levels[0].at("triangles") == 39544);
  CHECK(levels[0].at("psnr_carried").is_null()); // equal to (a): infinite
  CHECK(levels[0].at("background_fraction") == 0.0);
  CHECK(levels.back().at("triangles") == 790);
  for (const auto& l : levels) {
    CHECK(l.at("ms").get<double>() > 0.0);
    CHECK(l.at("by_eye").size() == 3);
  }
  const uint64_t chosen = j.at("chosen").at("triangles");
  bool listed = false;
  for (const auto& l : levels)
    listed = listed || l.at("triangles") == chosen;
  CHECK(listed);
  const auto& cal = j.at("calibration");
  CHECK(cal.at("focal_error_mm").get<double>() <= 5.0);
  CHECK(cal.at("iou").get<double>() >= 0.9999);
  CHECK(cal.at("cameras").size() == 3);
  for (const char* f : {"lod.json", "lod.csv", "lod.md", "lod_plot.svg", "lod_plot.png",
                        "fig7_views.png", "levels_default.png", "levels_gallery+120.png",
                        "levels_gallery-120.png", "background_default.png"})
    CHECK(fs::exists(s.dir / "lod" / f));
  CHECK(nlohmann::json::parse(slurp(s.dir / "lod" / "lod.json")) == j);
}
#endif
