// Site files: the default site, and every bad-input case of docs/TESTING.md that a
// site file can have, each named by file, line and field.
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include <projection/errors.h>
#include <projection/site.h>

using namespace projection;

namespace {

// Replaces the first occurrence of `from` in the default site by `to`.
std::string defaultWith(std::string_view from, std::string_view to) {
  std::string s(defaultSiteText());
  const size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  s.replace(at, from.size(), to);
  return s;
}

struct Failure {
  std::string field;
  int line = 0;
  std::string message;
};

// Parses and projects the text; returns what failed.
Failure failureOf(const std::string& text) {
  try {
    projectSite(parseSite(text, "bad.toml"));
  } catch (const InputError& e) {
    REQUIRE(e.file() == "bad.toml");
    return {e.field(), e.line(), e.what()};
  }
  FAIL("the site was accepted");
  return {};
}

int lineContaining(const std::string& text, std::string_view needle) {
  const size_t at = text.find(needle);
  REQUIRE(at != std::string::npos);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

} // namespace

TEST_CASE("the default site is the paper's theatre", "[projection][site]") {
  const Site s = defaultSite();
  REQUIRE(s.file == kDefaultSiteName);
  REQUIRE(s.viewing.window.centre.z == 0.80); // table top 80 cm above the floor
  REQUIRE(s.viewing.window.height == 1.60);   // about 160 cm long
  REQUIRE(s.projector);
  REQUIRE(s.projector->resolution == glm::ivec2(1024, 768));
  REQUIRE(s.keystone == KeystoneMode::Exact);
  // The built-in copy is the file shipped in sites/.
  std::ifstream f(std::string(RTB_SOURCE_DIR) + "/sites/gustavianum.toml");
  const std::string onDisk((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  REQUIRE(onDisk == defaultSiteText());
  // It is a valid set-up, and the projector lights the whole window.
  const SiteProjection sp = projectSite(s);
  for (dvec2 q : {dvec2(-1, -1), dvec2(1, -1), dvec2(1, 1), dvec2(-1, 1)}) {
    const dvec3 c = transformPoint(sp.clipFromWorld, sp.viewing.windowPoint(q));
    REQUIRE(std::abs(c.x) < 1.0);
    REQUIRE(std::abs(c.y) < 1.0);
  }
}

TEST_CASE("site files: optional keys and defaults", "[projection][site]") {
  std::string noProjector(defaultSiteText());
  noProjector = noProjector.substr(0, noProjector.find("[projector]"));
  const Site s = parseSite(noProjector, "plain.toml");
  REQUIRE_FALSE(s.projector);
  REQUIRE(s.keystone == KeystoneMode::None);
  REQUIRE(projectSite(s).keystone.matrix == dmat4(1.0));

  const Site near = parseSite(defaultWith("far = 10.0", "far = 10.0\nnear = 0.05"), "near.toml");
  REQUIRE(near.viewing.nearDistance == 0.05);
  REQUIRE(projectSite(near).viewing.near == 0.05);

  const Site paper = parseSite(
      defaultWith("keystone    = \"exact\"", "keystone = \"paper\"\nz_row = \"near-exact\""),
      "paper.toml");
  REQUIRE(paper.keystone == KeystoneMode::Paper);
  REQUIRE(paper.zRow == ZRow::NearExact);
  REQUIRE_NOTHROW(projectSite(paper));
  // Integers are numbers too.
  REQUIRE(parseSite(defaultWith("width  = 0.60", "width = 1"), "int.toml").viewing.window.width ==
          1.0);

  // The eye separation (stereo) and the head tracker's frame.
  REQUIRE(defaultSite().eyeSeparation == kDefaultEyeSeparation);
  REQUIRE_FALSE(defaultSite().tracker);
  const Site tracked = parseSite(std::string(defaultSiteText()) +
                                     "\n[tracker]\norigin = [0.0, -3.0, 2.0]\n"
                                     "x_axis = [2.0, 0.0, 0.0]\ny_axis = [0.0, 0.0, 1.0]\n",
                                 "tracked.toml");
  REQUIRE(tracked.tracker);
  REQUIRE(tracked.tracker->unitMetres == 0.01);
  // The tracker's x to the site's x, its y up, its z (x cross y) towards the site's -y; cm.
  const dvec3 e = tracked.tracker->toSite({10.0, 50.0, 20.0});
  REQUIRE(glm::length(e - dvec3(0.1, -3.2, 2.5)) < 1e-12);
  REQUIRE(parseSite(defaultWith("eye = [0.8, -2.5, 3.3]", "eye = [0.8, -2.5, 3.3]\n"
                                                          "eye_separation = 0.07"),
                    "sep.toml")
              .eyeSeparation == 0.07);
}

TEST_CASE("site files: every bad input names the file, line and field", "[projection][site]") {
  struct Case {
    const char* what;
    std::string text;
    std::string field;
    std::string lineOf; // text on the line the error must point at ("" = no line)
  };
  const std::vector<Case> cases = {
      {"malformed TOML", defaultWith("width  = 0.60", "width  = = 0.60"), "", "width  = ="},
      {"unknown key", defaultWith("width  = 0.60", "widht  = 0.60"), "window.widht", "widht"},
      {"unknown table", defaultWith("[viewer]", "[viewers]"), "viewers", "[viewers]"},
      {"missing key", defaultWith("height = 1.60", ""), "window.height", "[window]"},
      {"missing table", defaultWith("[frustum]\nfar = 10.0", ""), "frustum", ""},
      {"wrong type: string for a number", defaultWith("width  = 0.60", "width  = \"wide\""),
       "window.width", "\"wide\""},
      {"wrong type: number for a vector", defaultWith("eye = [0.8, -2.5, 3.3]", "eye = 3.3"),
       "viewer.eye", "eye = 3.3"},
      {"wrong arity", defaultWith("eye = [0.8, -2.5, 3.3]", "eye = [0.8, -2.5]"), "viewer.eye",
       "eye = [0.8, -2.5]"},
      {"wrong element type", defaultWith("eye = [0.8, -2.5, 3.3]", "eye = [0.8, \"x\", 3.3]"),
       "viewer.eye[1]", "eye = [0.8, \"x\""},
      {"float resolution", defaultWith("[1024, 768]", "[1024.0, 768]"), "projector.resolution[0]",
       "[1024.0, 768]"},
      {"zero resolution", defaultWith("[1024, 768]", "[1024, 0]"), "projector.resolution[1]",
       "[1024, 0]"},
      {"NaN", defaultWith("width  = 0.60", "width  = nan"), "window.width", "width  = nan"},
      {"Inf", defaultWith("eye = [0.8, -2.5, 3.3]", "eye = [0.8, -inf, 3.3]"), "viewer.eye[1]",
       "-inf"},
      {"huge", defaultWith("far = 10.0", "far = 1e300"), "frustum.far", "1e300"},
      {"width <= 0", defaultWith("width  = 0.60", "width  = 0.0"), "window.width", "width  = 0.0"},
      {"height <= 0", defaultWith("height = 1.60", "height = -1.6"), "window.height", "-1.6"},
      {"up not perpendicular", defaultWith("up     = [0.0, 1.0, 0.0]", "up     = [0.0, 1.0, 0.2]"),
       "window.up", "up     = [0.0, 1.0, 0.2]"},
      {"up zero", defaultWith("up     = [0.0, 1.0, 0.0]", "up     = [0.0, 0.0, 0.0]"), "window.up",
       "up     = [0.0, 0.0, 0.0]"},
      {"normal zero", defaultWith("normal = [0.0, 0.0, 1.0]", "normal = [0, 0, 0]"),
       "window.normal", "normal = [0, 0, 0]"},
      {"eye on the window plane", defaultWith("eye = [0.8, -2.5, 3.3]", "eye = [0.8, -2.5, 0.8]"),
       "viewer.eye", "eye = [0.8, -2.5, 0.8]"},
      {"eye behind the window", defaultWith("eye = [0.8, -2.5, 3.3]", "eye = [0.8, -2.5, 0.1]"),
       "viewer.eye", "eye = [0.8, -2.5, 0.1]"},
      {"far <= 0", defaultWith("far = 10.0", "far = 0"), "frustum.far", "far = 0"},
      {"near <= 0", defaultWith("far = 10.0", "far = 10.0\nnear = -0.1"), "frustum.near",
       "near = -0.1"},
      {"projector looking away",
       defaultWith("look_at     = [0.0, 0.0, 0.80]", "look_at     = [0.0, -6.0, 4.0]"),
       "projector.look_at", "look_at     = [0.0, -6.0, 4.0]"},
      {"a rear projector below the table whose image grazes it",
       defaultWith("position    = [0.0, -3.4, 2.6]", "position    = [0.0, -3.4, 0.5]"),
       "projector.look_at", "look_at     = [0.0, 0.0, 0.80]"},
      {"a projector in the table's plane",
       defaultWith("position    = [0.0, -3.4, 2.6]", "position    = [0.0, -3.4, 0.8]"),
       "projector.position", "position    = [0.0, -3.4, 0.8]"},
      {"keystone whose w changes sign over the viewport",
       defaultWith("throw_ratio = 2.8", "throw_ratio = 0.5"), "projector.look_at",
       "look_at     = [0.0, 0.0, 0.80]"},
      {"unknown keystone mode", defaultWith("\"exact\"", "\"exactly\""), "projector.keystone",
       "\"exactly\""},
      {"paper-printed with another z row",
       defaultWith("\"exact\"", "\"paper-printed\"\nz_row = \"near-exact\""), "projector.z_row",
       "z_row"},
      {"throw ratio <= 0", defaultWith("throw_ratio = 2.8", "throw_ratio = 0"),
       "projector.throw_ratio", "throw_ratio = 0"},
      {"eye separation too wide",
       defaultWith("eye = [0.8, -2.5, 3.3]", "eye = [0.8, -2.5, 3.3]\neye_separation = 0.8"),
       "viewer.eye_separation", "eye_separation = 0.8"},
      {"tracker axes not perpendicular",
       std::string(defaultSiteText()) + "\n[tracker]\norigin = [0, 0, 0]\nx_axis = [1, 0, 0]\n"
                                        "y_axis = [1, 1, 0]\n",
       "tracker.y_axis", "y_axis = [1, 1, 0]"},
      {"tracker axis zero",
       std::string(defaultSiteText()) + "\n[tracker]\norigin = [0, 0, 0]\nx_axis = [0, 0, 0]\n"
                                        "y_axis = [0, 1, 0]\n",
       "tracker.x_axis", "x_axis = [0, 0, 0]"},
      {"tracker unit zero",
       std::string(defaultSiteText()) + "\n[tracker]\norigin = [0, 0, 0]\nx_axis = [1, 0, 0]\n"
                                        "y_axis = [0, 1, 0]\nunit_m = 0\n",
       "tracker.unit_m", "unit_m = 0"},
      {"tracker unknown key",
       std::string(defaultSiteText()) + "\n[tracker]\norigin = [0, 0, 0]\nx_axis = [1, 0, 0]\n"
                                        "y_axis = [0, 1, 0]\nport = 4242\n",
       "tracker.port", "port = 4242"},
      {"up hint along the axis",
       defaultWith("up_hint     = [0.0, 0.0, 1.0]", "up_hint     = [0.0, 3.4, -1.8]"),
       "projector.up_hint", "up_hint     = [0.0, 3.4, -1.8]"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    const Failure f = failureOf(c.text);
    INFO(f.message);
    REQUIRE(f.field == c.field);
    if (!c.lineOf.empty())
      REQUIRE(f.line == lineContaining(c.text, c.lineOf));
    REQUIRE(f.message.find('\n') == std::string::npos);
    REQUIRE(f.message.rfind("bad.toml", 0) == 0);
  }
}

TEST_CASE("a missing site file is an input error naming it", "[projection][site]") {
  const std::string path = "/nonexistent/dir/site.toml";
  try {
    loadSite(path);
    FAIL("accepted a missing file");
  } catch (const InputError& e) {
    REQUIRE(e.file() == path);
    REQUIRE(std::string(e.what()).find("cannot open") != std::string::npos);
  }
}
