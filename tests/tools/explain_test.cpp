// rtb explain, run as a user runs it: the worksheet, the JSON keys, and bad input
// (exit code 2, one line naming the file and field, nothing on standard output).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <projection/keystone.h>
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

  // The worksheet by hand: the eye frame before the inverse, the corners in it, and the
  // keystone from D, alpha, Dn and s, equal to the exact one up to Dn (the default site holds
  // the paper's assumptions).
  const Viewing& v = sp.viewing;
  const std::vector<double> hunVP = numbers(j.at("eye_frame")[0]);
  REQUIRE(hunVP == std::vector<double>{v.h.x, v.u.x, v.n.x, v.VP.x});
  REQUIRE_THAT(numbers(j.at("corners_eye").at("C1")),
               Catch::Approx(std::vector<double>{v.left, v.bottom, -v.d}).margin(1e-12));
  REQUIRE_THAT(numbers(j.at("corners_eye").at("C2")),
               Catch::Approx(std::vector<double>{v.right, v.bottom, -v.d}).margin(1e-12));
  REQUIRE_THAT(numbers(j.at("corners_eye").at("C3")),
               Catch::Approx(std::vector<double>{v.left, v.top, -v.d}).margin(1e-12));
  const nlohmann::json& b = j.at("by_hand");
  const dvec3 e = sp.projector->parameters().position -
                  sp.keystone.paper.value_or(paperParameters(v, *sp.projector)).axisHit;
  REQUIRE(b.at("D").get<double>() == Approx(glm::length(e)).epsilon(1e-14));
  REQUIRE(b.at("Dn").get<double>() == Approx(2.0 * glm::length(e) / v.height).epsilon(1e-14));
  const double sa = b.at("sin_alpha").get<double>(), ca = b.at("cos_alpha").get<double>();
  REQUIRE(sa * sa + ca * ca == Approx(1.0).epsilon(1e-14));
  for (int k : {0, 1, 3})
    for (int c = 0; c < 4; ++c) {
      INFO("row " << k << " column " << c);
      REQUIRE(b.at("K_paper_over_Dn")[k][c].get<double>() ==
              Approx(j.at("keystone")[k][c].get<double>()).margin(1e-12));
    }
  REQUIRE(b.at("paper_vs_exact").get<double>() < 1e-12);
  REQUIRE(b.at("M").size() == 3);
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

TEST_CASE("rtb explain --set: a site field from the command line gives what editing the file "
          "gives, and the same errors naming --set and the key",
          "[tools][explain]") {
  struct Case {
    std::string from, to; // the edit of the default site's text
    std::string set;      // the same as --set
  };
  const std::vector<Case> good = {
      {"eye = [0.8, -2.5, 3.3]", "eye = [0.3,-2,2.5]", "viewer.eye=[0.3,-2,2.5]"},
      {"keystone    = \"exact\"", "keystone    = \"paper\"", "projector.keystone=\"paper\""},
      {"throw_ratio = 2.8", "throw_ratio = 2.2", "projector.throw_ratio=2.2"},
      {"far = 10.0", "far = 10.0\nnear = 1.5", "frustum.near=1.5"}, // a key the file lacks
  };
  for (const Case& c : good) {
    INFO(c.set);
    Scratch s;
    std::string text(defaultSiteText());
    const size_t at = text.find(c.from);
    REQUIRE(at != std::string::npos);
    text.replace(at, c.from.size(), c.to);
    std::ofstream(s.dir / "edited.toml") << text;
    const Run edited = rtb("explain --json --site \"" + (s.dir / "edited.toml").string() + "\"");
    const Run set = rtb("explain --json --set '" + c.set + "'");
    REQUIRE(edited.exitCode == 0);
    REQUIRE(set.exitCode == 0);
    nlohmann::json a = nlohmann::json::parse(edited.out), b = nlohmann::json::parse(set.out);
    a.erase("site");
    b.erase("site");
    REQUIRE(a == b);
    REQUIRE(a != nlohmann::json::parse(rtb("explain --json").out).erase("site")); // it moved
  }
  // The last of two wins; they apply to a --site file too.
  const Run twice =
      rtb("explain --json --set 'viewer.eye=[0,0,9]' --set 'viewer.eye=[0.3,-2,2.5]'");
  REQUIRE(nlohmann::json::parse(twice.out).at("d").get<double>() == Approx(1.7));

  struct Bad {
    std::string from, to, set, field, says;
  };
  const std::vector<Bad> bad = {
      {"eye = [0.8, -2.5, 3.3]", "eye = [0.3, -2]", "viewer.eye=[0.3,-2]", "viewer.eye",
       "must be an array of 3 numbers"},
      {"eye = [0.8, -2.5, 3.3]", "eye = [0.8, -2.5, -1.0]", "viewer.eye=[0.8,-2.5,-1.0]",
       "viewer.eye", "must be in front of the window plane"},
      {"up     = [0.0, 1.0, 0.0]", "up     = [0.0, 1.0, 1.0]", "window.up=[0,1,1]", "window.up",
       "must be perpendicular to window.normal"},
      {"height = 1.60", "height = \"tall\"", "window.height=\"tall\"", "window.height",
       "must be a number"},
      {"width  = 0.60", "widht  = 0.60", "window.widht=0.6", "window.widht", "unknown key"},
      {"", "", "bogus.x=1", "bogus.x", "unknown table"},
      {"", "", "viewer.eye=[1,2", "viewer.eye", "not a TOML value"},
      {"", "", "eye=[1,2,3]", "", "expected TABLE.KEY=VALUE"},
  };
  for (const Bad& c : bad) {
    INFO(c.set);
    const Run r = rtb("explain --set '" + c.set + "'");
    INFO(r.err);
    REQUIRE(r.exitCode == 2);
    REQUIRE(r.out.empty());
    REQUIRE(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    REQUIRE_THAT(r.err, Catch::Contains("<command line>: --set" +
                                        (c.field.empty() ? "" : " " + c.field) + ": "));
    REQUIRE_THAT(r.err, Catch::Contains(c.says));
    if (c.from.empty())
      continue;
    // The file with the same edit says the same, naming the file's line instead.
    Scratch s;
    std::string text(defaultSiteText());
    text.replace(text.find(c.from), c.from.size(), c.to);
    std::ofstream(s.dir / "bad.toml") << text;
    const Run f = rtb("explain --site \"" + (s.dir / "bad.toml").string() + "\"");
    REQUIRE(f.exitCode == 2);
    const std::string why = r.err.substr(r.err.find(c.field + ": ") + c.field.size() + 2);
    REQUIRE(f.err.substr(f.err.find(c.field + ": ") + c.field.size() + 2) == why);
  }
}
