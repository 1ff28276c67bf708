// rtb keystone, run as an installer runs it: the default site passes and shows how far
// off the printed matrix is; a user's matrix is checked; bad input is one line, exit 2.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <projection/keystone.h>
#include <projection/site.h>

#include "test_util.h"

namespace fs = std::filesystem;
using testutil::rtb;
using testutil::Scratch;
using testutil::slurp;

namespace {

std::string matrixJson(const projection::dmat4& K) {
  std::string rows;
  for (int r = 0; r < 4; ++r) {
    const projection::dvec4 x = projection::row(K, r);
    rows +=
        fmt::format("{}[{:.17g}, {:.17g}, {:.17g}, {:.17g}]", r ? ", " : "", x.x, x.y, x.z, x.w);
  }
  return "{\"matrix\": [" + rows + "]}";
}

} // namespace

TEST_CASE("rtb keystone with no arguments passes for the default site", "[tools][keystone]") {
  Scratch s;
  const fs::path out = s.dir / "ks";
  const testutil::Run r = rtb("keystone --out \"" + out.string() + "\"");
  INFO(r.out << r.err);
  REQUIRE(r.exitCode == 0);
  CHECK_THAT(r.out, Catch::Contains("rtb keystone: pass: exact lands within"));
  for (const char* mode : {"none ", "paper-printed ", "paper ", "exact "})
    CHECK_THAT(r.out, Catch::Contains(std::string("  ") + mode));
  for (const char* f : {"keystone.json", "frame_exact.png", "window_exact.png", "landing_exact.png",
                        "window_paper-printed.png", "landing_paper-printed.png",
                        "depth_paper_range.png", "depth_near-exact_w.png", "eye_table.png",
                        "eye_other_eye_direct.png", "eye_second_viewer_diff.png"})
    CHECK(fs::exists(out / f));
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "keystone.json"));
  CHECK(j.at("checked") == "exact");
  CHECK(j.at("within_bound") == true);
  const nlohmann::json& m = j.at("modes");
  CHECK(m.at("exact").at("max_mm").get<double>() < 1e-6);
  CHECK(m.at("exact").at("dots").at("missing") == 0);
  CHECK(m.at("exact").at("dots").at("max_px").get<double>() < 0.1);
  // How far off the printed matrix would have put the image, and each of its two faults
  // alone: the printed layout with the units normalised, the corrected one with D in metres.
  for (const char* bad : {"paper-printed", "printed-scaled", "paper-unscaled"}) {
    INFO(bad);
    CHECK(m.at(bad).at("max_mm").get<double>() > 100.0);
    CHECK(m.at(bad).at("within_bound") == false);
  }
  CHECK(m.at("paper").at("max_mm").get<double>() < 1e-6); // both fixed
  // Where nothing is clipped as far: the share of the projector's pixels, the same as rtb
  // explain's (the paper's row clips far everywhere here; near-exact about half the image).
  const testutil::Run e = rtb("explain --json");
  REQUIRE(e.exitCode == 0);
  const double explained = nlohmann::json::parse(e.out)
                               .at("keystone_depth")
                               .at("effective_far_unbounded_fraction")
                               .get<double>();
  const double swept =
      j.at("depth").at("near-exact").at("effective_far_unbounded_fraction").get<double>();
  CHECK(swept == explained);
  CHECK((swept > 0.3 && swept < 0.7));
  CHECK(j.at("depth").at("paper").at("effective_far_unbounded_fraction").get<double>() == 0.0);
  const double normalised =
      j.at("depth").at("normalised").at("effective_far_unbounded_fraction").get<double>();
  CHECK((normalised > 0.0 && normalised < swept));
  CHECK(m.at("none").at("within_bound") == false);
  // Depth: the near-exact row keeps everything, the paper's row clips where w' < w.
  CHECK(j.at("depth").at("near-exact").at("clips_kept_geometry") == false);
  CHECK(j.at("depth").at("normalised").at("clips_kept_geometry") == false);
  CHECK(j.at("depth").at("paper").at("clips_kept_geometry") == true);
  for (const char* z : {"paper", "normalised", "near-exact"}) {
    CHECK(j.at("depth").at(z).at("w_positive") == true);
    CHECK(j.at("depth").at(z).at("ordering_kept") == true);
  }
  // The illusion holds for the eye it was made for and degrades away from it.
  const nlohmann::json& eyes = j.at("eye").at("viewers");
  REQUIRE(eyes.size() == 3);
  CHECK(eyes[0].at("fraction_off").get<double>() < 0.01);
  CHECK(eyes[1].at("fraction_off").get<double>() > eyes[0].at("fraction_off").get<double>());
  CHECK(eyes[2].at("fraction_off").get<double>() > eyes[1].at("fraction_off").get<double>());
  CHECK(eyes[2].at("parallax_max_mm").get<double>() > 10.0);
}

TEST_CASE("rtb keystone --matrix checks a user's own matrix and --json reports it",
          "[tools][keystone]") {
  Scratch s;
  const projection::SiteProjection sp = projection::projectSite(projection::defaultSite());
  const std::string out = " --out \"" + (s.dir / "ks").string() + "\"";

  const std::string good = s.write("good.json", matrixJson(sp.keystone.matrix));
  const testutil::Run ok = rtb("keystone --json --matrix \"" + good + "\"" + out);
  INFO(ok.err);
  REQUIRE(ok.exitCode == 0);
  const nlohmann::json j = nlohmann::json::parse(ok.out);
  CHECK(j.at("checked") == "matrix");
  for (const char* mode : {"none", "paper-printed", "paper", "exact", "matrix"})
    for (const char* key : {"max_mm", "mean_mm", "max_px"})
      CHECK(j.at("modes").at(mode).contains(key));
  CHECK(j.at("modes").at("matrix").at("max_mm").get<double>() < 1e-6);

  // Off by 0.1 degree of image rotation: caught, the worst point named.
  const double a = 0.1 * 3.14159265358979 / 180.0;
  const projection::dmat4 R =
      projection::mat4FromRows(projection::dvec4(std::cos(a), -std::sin(a), 0, 0),
                               projection::dvec4(std::sin(a), std::cos(a), 0, 0),
                               projection::dvec4(0, 0, 1, 0), projection::dvec4(0, 0, 0, 1));
  const std::string bad = s.write("rotated.json", matrixJson(R * sp.keystone.matrix));
  const testutil::Run off = rtb("keystone --matrix \"" + bad + "\"" + out);
  CHECK(off.exitCode == 1);
  CHECK_THAT(off.out, Catch::Contains("worst point of matrix: window NDC"));
  CHECK_THAT(off.out, Catch::Contains("FAIL: matrix lands outside"));
}

TEST_CASE("rtb keystone: a site whose own mode lands off fails", "[tools][keystone]") {
  Scratch s;
  std::string text(projection::defaultSiteText());
  const size_t at = text.find("keystone    = \"exact\"");
  REQUIRE(at != std::string::npos);
  text.replace(at, 21, "keystone    = \"paper-printed\"");
  const std::string site = s.write("printed.toml", text);
  const testutil::Run r =
      rtb("keystone --site \"" + site + "\" --out \"" + (s.dir / "ks").string() + "\"");
  CHECK(r.exitCode == 1);
  CHECK_THAT(r.out, Catch::Contains("worst point of paper-printed"));
  CHECK_THAT(r.out, Catch::Contains("FAIL"));
}

TEST_CASE("rtb keystone: bad input is one line naming the file and field, exit 2",
          "[tools][keystone]") {
  Scratch s;
  const fs::path out = s.dir / "ks";
  auto check = [&](const std::string& args, const std::string& expect) {
    const testutil::Run r = rtb("keystone " + args + " --out \"" + out.string() + "\"");
    INFO(args << "\n" << r.err);
    CHECK(r.exitCode == 2);
    CHECK(r.out.empty());
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_THAT(r.err, Catch::Contains(expect));
    CHECK_FALSE(fs::exists(out)); // nothing written
  };
  auto matrix = [&](const std::string& name, const std::string& text) {
    return "--matrix \"" + s.write(name, text) + "\"";
  };
  check("--matrix \"" + (s.dir / "missing.json").string() + "\"",
        "missing.json: cannot open matrix file (No such file");
  const struct {
    const char* file;
    const char* text;
    const char* expect;
  } badFiles[] = {
      {"text.json", "not json", "text.json:1: not valid JSON (byte 1, near \"no\")"},
      // Numbers too large for a double once aborted with an uncaught exception.
      {"overflow.json", "{\"matrix\": [[1e400,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}",
       "overflow.json:1: the number \"1e400\" is too large for a double (byte 14)"},
      {"overflow5.json", "{\n\"matrix\": [\n[1,0,0,0],\n[0,1,0,0],\n[0,0,1,-1e999],\n[0,0,0,1]]}",
       "overflow5.json:5: the number \"-1e999\" is too large"},
      {"large.json", "{\"matrix\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1e7]]}",
       "large.json: matrix[3][3]: must be at most 1e+06 in absolute value"},
      {"key.json", "{\"matrix\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], \"m\": 1}",
       "key.json: m: unknown key"},
      {"rows.json", "{\"matrix\": [[1,0,0,0],[0,1,0,0],[0,0,1,0]]}",
       "rows.json: matrix: must be 4 rows of 4 numbers"},
      {"entry.json", "{\"matrix\": [[1,0,0,0],[0,1,\"x\",0],[0,0,1,0],[0,0,0,1]]}",
       "entry.json: matrix[1][2]: must be a finite number"},
      {"short.json", "{\"matrix\": [[1,0,0,0],[0,1,0],[0,0,1,0],[0,0,0,1]]}",
       "short.json: matrix[1]: must be a row of 4 numbers"},
      {"zfeeds.json", "{\"matrix\": [[1,0,0.5,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}",
       "zfeeds.json: matrix: the keystone matrix must not feed z into row 1"},
      {"flip.json", "{\"matrix\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,-1]]}",
       "flip.json: matrix: w' must stay > 0"},
  };
  for (const auto& bad : badFiles)
    check(matrix(bad.file, bad.text), bad.expect);
  std::string noProjector(projection::defaultSiteText());
  noProjector = noProjector.substr(0, noProjector.find("[projector]"));
  check("--site \"" + s.write("bare.toml", noProjector) + "\"",
        "bare.toml: projector: rtb keystone needs a [projector] section");
}
