// rtb explain, run as a user runs it: the worksheet, the JSON keys, and bad input
// (exit code 2, one line naming the file and field, nothing on standard output).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <projection/site.h>

#include "test_util.h"

namespace fs = std::filesystem;
using namespace projection;

namespace {

using testutil::rtb;
using testutil::Run;
using testutil::Scratch;

std::vector<double> numbers(const nlohmann::json& j) {
  return j.get<std::vector<double>>();
}

} // namespace

TEST_CASE("rtb explain prints the default worksheet", "[tools][explain]") {
  const Run r = rtb("explain");
  REQUIRE(r.exitCode == 0);
  REQUIRE(r.err.empty());
  for (const char* needle :
       {"sites/gustavianum.toml", "h = u x n", "d = (VP - C) . n", "P = VP - d n",
        "C1 = ", "C2 = ", "C3 = ", "left   = (C1 - P) . h", "bottom = (C1 - P) . u", "glFrustum(",
        "T = viewFromWorld", "clipFromWorld = K frustum T", "GL column-major array",
        "row-vector convention", "mathematics (rows", "mode exact", "field of view"})
    REQUIRE(r.out.find(needle) != std::string::npos);
}

TEST_CASE("rtb explain --json has the documented keys and the library's values",
          "[tools][explain]") {
  const Run r = rtb("explain --json");
  REQUIRE(r.exitCode == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"h", "u", "n", "VP", "P", "C1", "C2", "C3"}) {
    INFO(key);
    REQUIRE(j.at(key).is_array());
    REQUIRE(j.at(key).size() == 3);
  }
  for (const char* key : {"d", "left", "right", "bottom", "top", "near", "far"}) {
    INFO(key);
    REQUIRE(j.at(key).is_number());
  }
  for (const char* key : {"T", "frustum", "keystone", "clip_from_world"}) {
    INFO(key);
    REQUIRE(j.at(key).size() == 4);
    for (const auto& row : j.at(key))
      REQUIRE(row.size() == 4);
  }
  REQUIRE(j.at("keystone_mode") == "exact");
  REQUIRE(numbers(j.at("projector").at("resolution")) == std::vector<double>{1024, 768});
  REQUIRE(j.at("projector").at("fov_deg").at("horizontal").is_number());
  REQUIRE(j.at("projector").at("fov_deg").at("vertical").is_number());

  // The numbers are the library's, at full precision.
  const SiteProjection sp = projectSite(defaultSite());
  REQUIRE(j.at("d").get<double>() == sp.viewing.d);
  REQUIRE(j.at("left").get<double>() == sp.viewing.left);
  REQUIRE(j.at("far").get<double>() == sp.viewing.far);
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) {
      REQUIRE(j.at("clip_from_world")[i][c].get<double>() == sp.clipFromWorld[c][i]);
      REQUIRE(j.at("T")[i][c].get<double>() == sp.viewing.viewFromWorld[c][i]);
    }
}

TEST_CASE("rtb explain reads a site file given with --site", "[tools][explain]") {
  Scratch s;
  std::string text(defaultSiteText());
  text.replace(text.find("keystone    = \"exact\""), 21, "keystone = \"paper\"");
  std::ofstream(s.dir / "paper.toml") << text;
  const Run r = rtb("explain --json --site \"" + (s.dir / "paper.toml").string() + "\"");
  REQUIRE(r.exitCode == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  REQUIRE(j.at("keystone_mode") == "paper");
  REQUIRE(j.at("site") == (s.dir / "paper.toml").string());
  // The paper's assumptions, roll and lens shift among them; its depth: far clipped nowhere,
  // and geometry in front of the window kept that the undistorted frustum would clip.
  REQUIRE(j.at("paper").at("roll_deg").get<double>() == Approx(0.0).margin(1e-9));
  REQUIRE(numbers(j.at("paper").at("lens_shift")) == std::vector<double>{0, 0});
  REQUIRE(j.at("keystone_depth").at("effective_far_unbounded_fraction").get<double>() == 1.0);
  REQUIRE(j.at("keystone_depth").at("keeps_clipped_geometry") == true);
  REQUIRE(j.at("keystone_depth").at("clips_kept_geometry") == false);
  const Run t = rtb("explain --site \"" + (s.dir / "paper.toml").string() + "\"");
  REQUIRE(t.exitCode == 0);
  for (const char* says :
       {"alpha   vertical tilt, sin alpha = u . o", "roll about the axis", "lens shift (assumed 0)",
        "height tau/(rho D)", "unbounded at 100.00 % of the projector's pixels",
        "keeps what the undistorted frustum clips     = yes"})
    REQUIRE_THAT(t.out, Catch::Contains(says));
}

TEST_CASE("rtb explain: bad input is one line naming file and field, exit 2, no output",
          "[tools][explain]") {
  struct Case {
    const char* what;
    std::string from, to; // edit of the default site; from = "" writes no file at all
    std::string field;
  };
  const std::vector<Case> cases = {
      {"missing file", "", "", ""},
      {"malformed TOML", "[window]", "[window", ""},
      {"unknown key", "width  = 0.60", "widht  = 0.60", "window.widht"},
      {"wrong type", "height = 1.60", "height = \"tall\"", "window.height"},
      {"NaN", "far = 10.0", "far = nan", "frustum.far"},
      {"Inf", "throw_ratio = 2.8", "throw_ratio = inf", "projector.throw_ratio"},
      {"huge", "centre = [0.0, 0.0, 0.80]", "centre = [0.0, 1e9, 0.80]", "window.centre[1]"},
      {"width <= 0", "width  = 0.60", "width  = -0.6", "window.width"},
      {"height <= 0", "height = 1.60", "height = 0", "window.height"},
      {"up not perpendicular", "up     = [0.0, 1.0, 0.0]", "up     = [0.0, 1.0, 1.0]", "window.up"},
      {"up zero", "up     = [0.0, 1.0, 0.0]", "up     = [0, 0, 0]", "window.up"},
      {"d <= 0", "eye = [0.8, -2.5, 3.3]", "eye = [0.8, -2.5, -1.0]", "viewer.eye"},
      {"far <= 0", "far = 10.0", "far = -10.0", "frustum.far"},
      {"projector looking away", "look_at     = [0.0, 0.0, 0.80]", "look_at     = [0.0, -9.0, 5.0]",
       "projector.look_at"},
      {"w changes sign over the viewport", "throw_ratio = 2.8", "throw_ratio = 0.4",
       "projector.look_at"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    Scratch s;
    const fs::path site = s.dir / "bad site.toml";
    if (!c.from.empty()) {
      std::string text(defaultSiteText());
      const size_t at = text.find(c.from);
      REQUIRE(at != std::string::npos);
      text.replace(at, c.from.size(), c.to);
      std::ofstream(site) << text;
    }
    for (const char* json : {"", " --json"}) {
      const Run r = rtb("explain" + std::string(json) + " --site \"" + site.string() + "\"");
      INFO("stderr: " << r.err);
      REQUIRE(r.exitCode == 2);
      REQUIRE(r.out.empty());
      REQUIRE(std::count(r.err.begin(), r.err.end(), '\n') == 1);
      REQUIRE(r.err.find(site.string()) != std::string::npos);
      if (!c.field.empty())
        REQUIRE(r.err.find(": " + c.field + ": ") != std::string::npos);
    }
    // Nothing was written beside the site file.
    REQUIRE(std::distance(fs::directory_iterator(s.dir), fs::directory_iterator()) ==
            (c.from.empty() ? 0 : 1));
  }
}

TEST_CASE("rtb: unknown options are bad input", "[tools][explain]") {
  const Run r = rtb("explain --sight x.toml");
  REQUIRE(r.exitCode == 2);
  REQUIRE(r.out.empty());
  REQUIRE(std::count(r.err.begin(), r.err.end(), '\n') == 1);
}
