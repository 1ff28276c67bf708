// The figures of the set-up (figures/setup_figures.h) held to the projection library: each
// labelled point is drawn where the geometry puts it, computed here from the site's fields
// or by the projector model, not by the figure's own code; and rtb figure as a user runs it.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>

#include <OpenImageIO/imageio.h>
#include <catch2/catch.hpp>
#include <figures/setup_figures.h>

#include <projection/keystone.h>
#include <projection/landing.h>
#include <projection/site.h>

#include "test_util.h"

namespace fs = std::filesystem;
using glm::dvec2;
using glm::dvec3;
using testutil::rtb;
using testutil::Scratch;
using testutil::slurp;

namespace {

projection::SiteProjection siteWith(std::vector<projection::SiteOverride> set) {
  return projection::projectSite(projection::defaultSite(set));
}

const figures::SetupFigure& figureNamed(const std::vector<figures::SetupFigure>& all,
                                        const std::string& name) {
  for (const figures::SetupFigure& f : all)
    if (f.name == name)
      return f;
  FAIL("no figure " << name);
  return all.front();
}

// The plane homography taking four points a[i] to b[i] (a DLT with h33 = 1, solved by
// Gaussian elimination with partial pivoting).
std::array<double, 9> homography(const std::array<dvec2, 4>& a, const std::array<dvec2, 4>& b) {
  double m[8][9] = {};
  for (int i = 0; i < 4; ++i) {
    const double x = a[static_cast<size_t>(i)].x, y = a[static_cast<size_t>(i)].y;
    const double u = b[static_cast<size_t>(i)].x, v = b[static_cast<size_t>(i)].y;
    const double r0[9] = {x, y, 1, 0, 0, 0, -u * x, -u * y, u};
    const double r1[9] = {0, 0, 0, x, y, 1, -v * x, -v * y, v};
    for (int k = 0; k < 9; ++k) {
      m[2 * i][k] = r0[k];
      m[2 * i + 1][k] = r1[k];
    }
  }
  for (int c = 0; c < 8; ++c) {
    int p = c;
    for (int r = c + 1; r < 8; ++r)
      if (std::abs(m[r][c]) > std::abs(m[p][c]))
        p = r;
    for (int k = 0; k < 9; ++k)
      std::swap(m[c][k], m[p][k]);
    for (int r = 0; r < 8; ++r)
      if (r != c) {
        const double f = m[r][c] / m[c][c];
        for (int k = 0; k < 9; ++k)
          m[r][k] -= f * m[c][k];
      }
  }
  std::array<double, 9> h{};
  for (int c = 0; c < 8; ++c)
    h[static_cast<size_t>(c)] = m[c][8] / m[c][c];
  h[8] = 1;
  return h;
}

dvec2 apply(const std::array<double, 9>& h, dvec2 p) {
  const double w = h[6] * p.x + h[7] * p.y + h[8];
  return {(h[0] * p.x + h[1] * p.y + h[2]) / w, (h[3] * p.x + h[4] * p.y + h[5]) / w};
}

// The value printed after "name = " in a figure's values.
double valueOf(const figures::SetupFigure& f, const std::string& name) {
  for (const std::string& v : f.values)
    if (v.rfind(name + " = ", 0) == 0)
      return std::stod(v.substr(name.size() + 3));
  FAIL("no value " << name);
  return 0;
}

} // namespace

TEST_CASE("figure 1: the points on the window plane are drawn in one perspective of it, P and H "
          "where the site's eye and optical axis meet it",
          "[figures]") {
  // The optical axis aimed off the centre, so that H is a point of its own.
  const auto sp = siteWith({{"projector.look_at", "[0.1, 0.3, 0.8]"}});
  const auto f = figureNamed(figures::setupFigures(sp), "setup");
  // The window from the site file's fields: C (0, 0, 0.8), h = up x n = x, width 0.6,
  // height 1.6. C1 is lower left, C2 lower right, C3 upper left, C4 (unlabelled) upper right.
  const auto toPage =
      homography({dvec2(-1, -1), dvec2(1, -1), dvec2(-1, 1), dvec2(1, 1)},
                 {f.mark("C1").at, f.mark("C2").at, f.mark("C3").at, f.mark("C4").at});
  CHECK(glm::length(apply(toPage, dvec2(0, 0)) - f.mark("C").at) < 1e-6);
  // P: the eye (0.8, -2.5, 3.3) straight down onto the table; H: the look-at point itself.
  const dvec2 pNdc(0.8 / 0.3, -2.5 / 0.8), hNdc(0.1 / 0.3, 0.3 / 0.8);
  CHECK(glm::length(apply(toPage, pNdc) - f.mark("P").at) < 1e-6);
  CHECK(glm::length(apply(toPage, hNdc) - f.mark("H").at) < 1e-6);
  // VP and PS above the table: on the side of the window's image that n points to.
  const dvec2 c = f.mark("C").at, n = f.mark("n").at - c;
  CHECK(glm::dot(f.mark("VP").at - f.mark("P").at, n) > 0);
  CHECK(glm::length(f.mark("VP").at - f.mark("P").at) > 0);
  // Every mark on the page.
  for (const figures::Mark& m : f.marks) {
    INFO(m.label);
    CHECK((m.at.x > 0 && m.at.x < f.sizeMm.x && m.at.y > 0 && m.at.y < f.sizeMm.y));
  }
}

TEST_CASE("figure 2: the side view draws D and alpha as the paper's parameters are, and y splits "
          "into y sin(alpha) along the axis and y cos(alpha) across it",
          "[figures]") {
  for (const std::string position : {"[0.0, -3.4, 2.6]", "[0.0, -2.0, 3.4]", "[0.0, 1.5, 2.9]"}) {
    INFO(position);
    const auto sp = siteWith({{"projector.position", position}});
    const auto f = figureNamed(figures::setupFigures(sp), "side");
    const projection::PaperParameters pp = projection::paperParameters(sp.viewing, *sp.projector);
    const dvec2 ps = f.mark("PS").at, h = f.mark("H").at, y = f.mark("Y").at, foot = f.mark("F").at;
    const double yMetres = valueOf(f, "y");
    const double scale = glm::length(y - h) / std::abs(yMetres);
    CHECK(glm::length(h - ps) / scale == Approx(pp.D).epsilon(1e-9));
    CHECK(valueOf(f, "D = |PS - H|") == Approx(pp.D).margin(5e-4));
    // alpha: from the window normal (straight down the page) to the axis.
    const dvec2 axis = glm::normalize(h - ps);
    CHECK(std::acos(-axis.y) == Approx(std::abs(pp.alpha)).epsilon(1e-9));
    CHECK(glm::length(foot - h) / scale == Approx(std::abs(yMetres * pp.sinAlpha)).epsilon(1e-9));
    CHECK(glm::length(y - foot) / scale == Approx(std::abs(yMetres) * pp.cosAlpha).epsilon(1e-9));
    // F on the optical axis, the angle at F right.
    CHECK(std::abs(axis.x * (foot - ps).y - axis.y * (foot - ps).x) < 1e-6);
    CHECK(std::abs(glm::dot(glm::normalize(y - foot), axis)) < 1e-9);
  }
}

TEST_CASE("figure 3: the pre-warped window's corners are drawn at the projector pixels whose light "
          "reaches them, and the footprint where the projector lights",
          "[figures]") {
  const dvec3 C1(-0.3, -0.8, 0.8), C2(0.3, -0.8, 0.8), C3(-0.3, 0.8, 0.8);
  for (const std::string keystone : {"\"exact\"", "\"none\""}) {
    INFO(keystone);
    const auto sp = siteWith({{"projector.keystone", keystone}});
    const auto f = figureNamed(figures::setupFigures(sp), "prewarp");
    const dvec2 lo = f.mark("image(-1,-1)").at, hi = f.mark("image(1,1)").at;
    auto ndc = [&](const std::string& label) {
      return 2.0 * (f.mark(label).at - lo) / (hi - lo) - 1.0;
    };
    const std::pair<std::string, dvec3> corners[] = {{"C1", C1}, {"C2", C2}, {"C3", C3}};
    for (const auto& [name, world] : corners) {
      INFO(name);
      // exact: the physical projector's pixel through the corner; none: the eye's own image,
      // the window's NDC corner (the orthoscopic property).
      const dvec2 expected =
          keystone == "\"exact\"" ? *sp.projector->ndcThrough(world) : sp.viewing.windowNdc(world);
      CHECK(glm::length(ndc(name + "'") - expected) < 1e-9);
    }
    // The table panel: page to metres along h and u, from the window's corners.
    const dvec2 o = f.mark("C1").at, ex = (f.mark("C2").at - o) / 0.6,
                ey = (f.mark("C3").at - o) / 1.6;
    for (const auto& [name, q] :
         {std::pair{"lit(-1,-1)", dvec2(-1, -1)}, std::pair{"lit(1,-1)", dvec2(1, -1)},
          std::pair{"lit(1,1)", dvec2(1, 1)}, std::pair{"lit(-1,1)", dvec2(-1, 1)}}) {
      INFO(name);
      const dvec3 lit =
          *sp.projector->litPoint(q, projection::Plane{dvec3(0, 0, 0.8), dvec3(0, 0, 1)});
      const dvec2 onTable = o + (lit.x + 0.3) * ex + (lit.y + 0.8) * ey;
      CHECK(glm::length(onTable - f.mark(name).at) < 1e-6);
    }
  }
}

TEST_CASE(
    "figure 4: depth along a projector line under each z row: near-exact keeps near at -1, "
    "normalised clips nothing, paper clips, and the same effective far as rtb keystone's sweep",
    "[figures]") {
  const auto sp = siteWith({});
  const int width = sp.projector->parameters().resolution.x;
  const auto lines = figures::depthAlongColumn(sp, width / 2);
  REQUIRE(lines.size() == 3);
  const projection::DepthSweep sweep =
      projection::depthSweep(sp.keystone.matrix, sp.viewing, *sp.projector);
  bool paperClips = false;
  for (const figures::DepthRow& r : lines) {
    INFO(projection::toString(r.zRow));
    REQUIRE(r.column.size() == 768);
    for (size_t j = 0; j < r.column.size(); ++j) {
      if (r.zRow == projection::ZRow::NearExact) {
        CHECK(std::abs(r.nearNdc[j] + 1.0) < 1e-12);
        const double swept = sweep.effectiveFar[j * static_cast<size_t>(width) + width / 2];
        CHECK((std::isinf(r.effectiveFar[j]) ? swept == 0 || std::isinf(swept)
                                             : std::abs(swept - r.effectiveFar[j]) < 1e-9 * swept));
      }
      if (r.zRow == projection::ZRow::Normalised)
        CHECK((r.nearNdc[j] >= -1.0 - 1e-12 && r.farNdc[j] <= 1.0 + 1e-12));
      if (r.zRow == projection::ZRow::Paper && (r.nearNdc[j] < -1.0 || r.farNdc[j] > 1.0))
        paperClips = true;
    }
  }
  CHECK(paperClips);
  // The unbounded count along the column is the sweep's on that column.
  size_t unbounded = 0, sweptUnbounded = 0;
  for (size_t j = 0; j < 768; ++j) {
    unbounded += std::isinf(lines[2].effectiveFar[j]) ? 1 : 0;
    const double swept = sweep.effectiveFar[j * static_cast<size_t>(width) + width / 2];
    sweptUnbounded += std::isinf(swept) ? 1 : 0;
  }
  CHECK(unbounded > 0);
  CHECK(unbounded == sweptUnbounded);
}

TEST_CASE("figures are drawn where their marks say: VP in figure 1 and PS in figure 2 are "
          "discs of their colour in the PNG",
          "[figures]") {
  const auto all = figures::setupFigures(siteWith({}));
  const std::pair<std::string, std::array<int, 3>> probes[] = {{"setup:VP", {13, 128, 51}},
                                                               {"side:PS", {217, 107, 5}}};
  for (const auto& [probe, rgb] : probes) {
    INFO(probe);
    const std::string name = probe.substr(0, probe.find(':')),
                      label = probe.substr(probe.find(':') + 1);
    const figures::SetupFigure& f = figureNamed(all, name);
    constexpr double kDpi = 100;
    figures::Canvas c(f.sizeMm, kDpi);
    f.draw(c);
    int w = 0, h = 0;
    const std::vector<uint32_t> px = c.pixels(w, h);
    const dvec2 at = f.mark(label).at * (kDpi / 25.4);
    const int x = static_cast<int>(at.x), y = h - 1 - static_cast<int>(at.y);
    const uint32_t p = px[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)];
    CHECK(std::abs(static_cast<int>(p & 0xFF) - rgb[0]) <= 3);
    CHECK(std::abs(static_cast<int>((p >> 8) & 0xFF) - rgb[1]) <= 3);
    CHECK(std::abs(static_cast<int>((p >> 16) & 0xFF) - rgb[2]) <= 3);
  }
}

TEST_CASE("rtb figure writes every figure as SVG, PDF and PNG and prints what they show",
          "[tools][figures]") {
  Scratch s;
  const fs::path out = s.dir / "fig";
  const testutil::Run r = rtb("figure --dpi 60 --out \"" + out.string() + "\"");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  CHECK(r.out.find("D = |PS - H| = 3.847 m") != std::string::npos);
  CHECK(r.out.find("alpha = asin(u . o) = 62.10") != std::string::npos);
  CHECK(r.out.find("d = (VP - C) . n = 2.500 m") != std::string::npos);
  const auto all = figures::setupFigures(siteWith({}));
  REQUIRE(all.size() == 4);
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    (void)e;
    ++files;
  }
  CHECK(files == 12);
  for (const figures::SetupFigure& f : all) {
    INFO(f.name);
    CHECK(slurp(out / (f.name + ".pdf")).rfind("%PDF-", 0) == 0);
    CHECK(slurp(out / (f.name + ".svg")).find("<svg") != std::string::npos);
    auto in = OIIO::ImageInput::open((out / (f.name + ".png")).string());
    REQUIRE(in);
    CHECK(in->spec().width == static_cast<int>(std::lround(f.sizeMm.x * 60 / 25.4)));
    CHECK(in->spec().height == static_cast<int>(std::lround(f.sizeMm.y * 60 / 25.4)));
    in->close();
  }
}

TEST_CASE(
    "rtb figure: a site without a projector gets the overview alone, and bad input writes nothing",
    "[tools][figures]") {
  Scratch s;
  std::string text(projection::defaultSiteText());
  text = text.substr(0, text.find("[projector]"));
  const std::string site = s.write("bare.toml", text);
  const fs::path out = s.dir / "bare";
  const testutil::Run r =
      rtb("figure --dpi 40 --site \"" + site + "\" --out \"" + out.string() + "\"");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  CHECK(r.out.find("need a projector") != std::string::npos);
  CHECK(fs::exists(out / "setup.svg"));
  CHECK(!fs::exists(out / "side.svg"));

  const fs::path none = s.dir / "none";
  const std::string file = s.write("a_file", "kept\n");
  const std::pair<std::string, std::string> bad[] = {
      {"--row 768", "--row"},
      {"--row -3", "--row"},
      {"--row abc", "--row"},
      {"--dpi 5", "--dpi"},
      {"--dpi 2000", "--dpi"},
      {"--set viewer.eye=[0,0,0.5]", "viewer.eye"},
      {"--set viewer.eye", "--set"},
      {"--site \"" + (s.dir / "missing.toml").string() + "\"", "missing.toml"}};
  for (const auto& [args, names] : bad) {
    INFO(args);
    const testutil::Run b = rtb("figure " + args + " --out \"" + none.string() + "\"");
    INFO(b.err);
    CHECK(b.exitCode == 2);
    CHECK(b.err.find(names) != std::string::npos);
    CHECK(std::count(b.err.begin(), b.err.end(), '\n') == 1);
    CHECK(b.out.empty());
  }
  CHECK(!fs::exists(none));
  // --out naming a file: refused, the file kept.
  const testutil::Run onFile = rtb("figure --dpi 40 --out \"" + file + "\"");
  CHECK(onFile.exitCode == 2);
  CHECK(onFile.err.find("a_file") != std::string::npos);
  CHECK(slurp(file) == "kept\n");
}

TEST_CASE("figures of unusual set-ups draw cleanly: a wall, an overhead and a rear projector, a "
          "far one, lens shift, an explicit near",
          "[figures]") {
  const std::vector<std::vector<projection::SiteOverride>> sites = {
      {{"window.normal", "[0,-1,0]"},
       {"window.up", "[0,0,1]"},
       {"window.centre", "[0,1,1.5]"},
       {"projector.look_at", "[0,1,1.5]"},
       {"viewer.eye", "[0.3,-2,1.7]"}},
      {{"projector.position", "[0,0,3.4]"}, {"projector.up_hint", "[0,1,0]"}},
      {{"projector.position", "[0,0,-6]"}, {"projector.up_hint", "[0,1,0]"}},
      {{"projector.position", "[3000,-9000,9000]"}, {"projector.throw_ratio", "90"}},
      {{"projector.lens_shift", "[0.3,0.5]"}},
      {{"frustum.near", "1.0"}, {"frustum.far", "0.5"}}};
  for (size_t k = 0; k < sites.size(); ++k) {
    INFO("site " << k);
    const auto all = figures::setupFigures(siteWith(sites[k]));
    CHECK(all.size() == 4);
    for (const figures::SetupFigure& f : all) {
      INFO(f.name);
      for (const figures::Mark& m : f.marks) {
        INFO(m.label);
        CHECK((std::isfinite(m.at.x) && std::isfinite(m.at.y)));
      }
      figures::Canvas c(f.sizeMm, 20);
      f.draw(c);
      CHECK_NOTHROW(c.finish()); // cairo's status: no NaN or bad path reached it
    }
  }
}
