// The landing error of keystone matrices (docs/keystone.md): exact lands within the bound
// everywhere, paper does for the paper's own geometry, the printed matrix and no
// correction are far off, a slightly wrong user matrix is caught; and what each z row
// does to depth, pixel by pixel.
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include <catch2/catch.hpp>

#include <projection/keystone.h>
#include <projection/landing.h>
#include <projection/site.h>

#include "projection/test_sites.h"

using namespace projection;

namespace {

LandingReport landingOfMode(KeystoneMode mode, const Viewing& v, const ProjectorModel& p) {
  return measureLanding(computeKeystone(mode, std::nullopt, v, &p).matrix, v, p);
}

// K followed by a rotation of the projector image by `deg` about its centre.
dmat4 rotatedInImage(const dmat4& K, double deg) {
  const double a = deg * std::numbers::pi / 180.0, c = std::cos(a), s = std::sin(a);
  return mat4FromRows(dvec4(c, -s, 0, 0), dvec4(s, c, 0, 0), dvec4(0, 0, 1, 0), dvec4(0, 0, 0, 1)) *
         K;
}

} // namespace

TEST_CASE("exact lands within the bound everywhere: the default site and random sites",
          "[projection][landing]") {
  const SiteProjection sp = projectSite(defaultSite());
  const LandingReport r = landingOfMode(KeystoneMode::Exact, sp.viewing, *sp.projector);
  CHECK(r.samples == 129u * 97u);
  CHECK(r.lost == 0);
  CHECK(r.maxMm < 1e-6);
  CHECK(r.maxPx < 1e-6);
  CHECK(r.withinBound());

  std::mt19937_64 rng(20261214);
  for (int k = 0; k < 60; ++k) {
    const testing::RandomSetup s = testing::randomSetup(rng);
    const ProjectorModel pm(s.projector);
    const LandingReport e = landingOfMode(KeystoneMode::Exact, s.viewing, pm);
    INFO("random site " << k << ": max " << e.maxMm << " mm, " << e.maxPx << " px");
    CHECK(e.samples == 129u * 97u); // randomSetup lights the whole window
    CHECK(e.withinBound());
    CHECK(e.maxPx < 1e-6);
  }
}

TEST_CASE("paper lands within the bound for a pure vertical tilt on the optical axis",
          "[projection][landing]") {
  for (double tilt : {0.0, 25.0, 45.0, 62.0})
    for (double throwRatio : {1.2, 2.8}) {
      const testing::PaperGeometry g = testing::paperGeometry(tilt, 3.85, throwRatio);
      const ProjectorModel pm(g.projector);
      const LandingReport r = landingOfMode(KeystoneMode::Paper, g.viewing, pm);
      INFO("tilt " << tilt << " throw " << throwRatio << ": " << r.maxMm << " mm");
      CHECK(r.samples > 0);
      CHECK(r.withinBound());
    }
  // A horizontal part in the tilt breaks the paper's assumption: far off the bound.
  testing::PaperGeometry g = testing::paperGeometry(50.0, 3.85, 2.0);
  g.projector.position.x += 1.0;
  const ProjectorModel pm(g.projector);
  const LandingReport r = landingOfMode(KeystoneMode::Paper, g.viewing, pm);
  CHECK_FALSE(r.withinBound());
  CHECK(r.maxMm > 10.0);
}

TEST_CASE("no correction and the printed matrix land far off, and say where",
          "[projection][landing]") {
  const SiteProjection sp = projectSite(defaultSite());
  for (KeystoneMode mode : {KeystoneMode::None, KeystoneMode::PaperPrinted}) {
    const LandingReport r = landingOfMode(mode, sp.viewing, *sp.projector);
    INFO(toString(mode) << ": max " << r.maxMm << " mm, mean " << r.meanMm << " mm");
    CHECK_FALSE(r.withinBound());
    CHECK(r.maxMm > 200.0 * kLandingBoundMm);
    CHECK(r.meanMm > 100.0 * kLandingBoundMm);
    CHECK(r.maxPx > 100.0 * kLandingBoundPx);
    // The worst point is the sample with the largest error (lost points first).
    const LandingPoint w =
        landingOf(computeKeystone(mode, std::nullopt, sp.viewing, &*sp.projector).matrix,
                  sp.viewing, *sp.projector, r.worst.q);
    CHECK(w.errorMm == r.worst.errorMm);
  }
}

TEST_CASE("a user matrix off by a small rotation is caught", "[projection][landing]") {
  const SiteProjection sp = projectSite(defaultSite());
  const dmat4 exact =
      computeKeystone(KeystoneMode::Exact, std::nullopt, sp.viewing, &*sp.projector).matrix;
  // 0.1 degree of image rotation moves the far end of a 1.6 m table by about 1.4 mm.
  const LandingReport r = measureLanding(rotatedInImage(exact, 0.1), sp.viewing, *sp.projector);
  CHECK_FALSE(r.withinBound());
  CHECK(r.maxMm > 1.0);
  CHECK(r.maxMm < 3.0);
  // Far below the bound, a rotation passes: the check measures, it does not guess.
  const LandingReport tiny =
      measureLanding(rotatedInImage(exact, 0.001), sp.viewing, *sp.projector);
  CHECK(tiny.withinBound());
  CHECK(tiny.maxMm > 0.0);
}

TEST_CASE("depth under the keystone, pixel by pixel, for each z row", "[projection][landing]") {
  std::mt19937_64 rng(7);
  std::vector<std::pair<Viewing, Projector>> setups;
  const SiteProjection sp = projectSite(defaultSite());
  setups.emplace_back(sp.viewing, sp.projector->parameters());
  for (int k = 0; k < 12; ++k) {
    const testing::RandomSetup s = testing::randomSetup(rng);
    setups.emplace_back(s.viewing, s.projector);
  }
  for (const auto& [v, proj] : setups) {
    const ProjectorModel pm(proj);
    const dmat4 K = computeKeystone(KeystoneMode::Exact, std::nullopt, v, &pm).matrix;
    for (ZRow z : {ZRow::Paper, ZRow::Normalised, ZRow::NearExact}) {
      const dmat4 Kz = withZRow(K, z, v, "test");
      const DepthEffect e = analyseKeystone(Kz, v, "test");
      bool anyClipping = false;
      for (int j = 0; j <= 32; ++j)
        for (int i = 0; i <= 32; ++i) {
          const dvec2 p(-1.0 + i / 16.0, -1.0 + j / 16.0);
          const std::optional<DepthAt> a = depthAt(Kz, v, p);
          REQUIRE(a);
          REQUIRE(a->g > 0.0);                   // w' > 0
          REQUIRE(a->farNdc > a->nearNdc);       // ordering kept
          REQUIRE(a->g >= e.gMin * (1 - 1e-12)); // the corners hold the extremes
          REQUIRE(a->g <= e.gMax * (1 + 1e-12));
          anyClipping = anyClipping || a->clipsKept;
          if (z != ZRow::Paper) { // nothing the undistorted frustum keeps is clipped
            REQUIRE(a->nearNdc >= -1.0 - 1e-12);
            REQUIRE(a->farNdc <= 1.0 + 1e-12);
          }
          if (z == ZRow::NearExact) // the near plane stays exactly where it was
            REQUIRE(a->nearNdc == Approx(-1.0).margin(1e-12));
        }
      if (z == ZRow::Paper) // the paper's row clips where g < 1: detected
        CHECK(anyClipping == (e.gMin < 1.0 - 1e-9));
      else
        CHECK_FALSE(e.clipsKeptGeometry);
    }
  }
}

TEST_CASE("the depth sweep and the parallax rtb keystone reports", "[projection][landing]") {
  const SiteProjection sp = projectSite(defaultSite());
  const Viewing& v = sp.viewing;
  const ProjectorModel& p = *sp.projector;
  // Every pixel agrees with depthAt at its centre; the ranges hold the extremes.
  for (ZRow z : {ZRow::Paper, ZRow::Normalised, ZRow::NearExact}) {
    const dmat4 Kz = withZRow(sp.keystone.matrix, z, v, "test");
    const DepthSweep d = depthSweep(Kz, v, p);
    REQUIRE(d.width == p.parameters().resolution.x);
    REQUIRE(d.g.size() == size_t(d.width) * d.height);
    REQUIRE(d.nonPositive == 0);
    REQUIRE(d.orderingKept);
    for (const auto& [i, j] :
         {std::pair{0, 0}, {d.width - 1, 0}, {17, 401}, {d.width - 1, d.height - 1}}) {
      const auto a = depthAt(Kz, v, p.pixelToNdc(dvec2(i + 0.5, j + 0.5)));
      REQUIRE(a);
      const size_t k = size_t(j) * d.width + i;
      REQUIRE(d.g[k] == a->g);
      REQUIRE(d.rangeUsed[k] == a->rangeUsed);
      REQUIRE(d.bitsLost[k] == -std::log2(a->rangeUsed));
      REQUIRE(d.gRange.lo <= a->g);
      REQUIRE(d.gRange.hi >= a->g);
    }
  }
  // A matrix whose w' changes sign over the image: counted, and ordering is lost.
  dmat4 flip(1.0);
  setRow(flip, 3, dvec4(1.0, 0.0, 0.0, 0.0)); // w' = x
  const DepthSweep bad = depthSweep(flip, v, p);
  REQUIRE(bad.nonPositive > 0);
  REQUIRE_FALSE(bad.orderingKept);

  // Parallax: none for one eye, none for points on the window plane; for a point at
  // depth t below the plane and eyes e apart at height d, e t / (d + t) on the window.
  const dvec3 below = v.C - 0.3 * v.n;
  const std::vector<dvec3> points = {v.C, v.C + 0.2 * v.h, below};
  REQUIRE(parallaxOnWindow(v, v.VP, v.VP, points).maxMm == 0.0);
  const dvec3 other = v.VP + 0.065 * v.h;
  const Parallax onPlane = parallaxOnWindow(v, v.VP, other, std::span(points.data(), 2));
  REQUIRE(onPlane.maxMm < 1e-9);
  const Parallax par = parallaxOnWindow(v, v.VP, other, points);
  REQUIRE(par.maxMm == Approx(1e3 * 0.065 * 0.3 / (v.d + 0.3)).epsilon(1e-12));
  REQUIRE(par.meanMm == Approx(par.maxMm / 3).epsilon(1e-9));
}
