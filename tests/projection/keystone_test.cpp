// Keystone correction (eq. 13-14): the printed matrix, the corrected one, the exact
// homography, and what each does to w and depth.
#include <numbers>

#include <catch2/catch.hpp>

#include <projection/errors.h>
#include <projection/keystone.h>
#include <projection/landing.h>
#include <projection/site.h>

#include "projection/test_sites.h"

using namespace projection;
using Catch::Matchers::WithinAbs;
using testing::PaperGeometry;
using testing::paperGeometry;

namespace {

// Eq. 13: the pre-distorted position (xc, yc) of the undistorted (x, y), all lengths
// in one unit.
dvec2 eq13(double D, double alpha, double x, double y) {
  const double den = D + std::sin(alpha) * y;
  return dvec2(D * x / den, D * std::cos(alpha) * y / den);
}

dvec2 applyXY(const dmat4& K, double x, double y) {
  const dvec4 c = K * dvec4(x, y, 0.0, 1.0);
  return dvec2(c.x, c.y) / c.w;
}

} // namespace

TEST_CASE("the printed matrix violates eq. 13, the corrected one satisfies it",
          "[projection][keystone]") {
  std::mt19937_64 rng(13);
  int printedWrong = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double D = testing::uniform(rng, 1.0, 6.0);
    const double alpha = testing::uniform(rng, -1.2, 1.2);
    const double x = testing::uniform(rng, -0.8, 0.8), y = testing::uniform(rng, -0.8, 0.8);
    const dvec2 want = eq13(D, alpha, x, y);
    REQUIRE(glm::length(applyXY(paperCorrectedMatrix(D, alpha), x, y) - want) < 1e-12);
    if (glm::length(applyXY(paperPrintedMatrix(D, alpha), x, y) - want) > 1e-3)
      ++printedWrong;
  }
  REQUIRE(printedWrong > 190);
  // The printed layout is right only when read as an OpenGL column-major array.
  const dmat4 printed = paperPrintedMatrix(3.0, 0.7);
  REQUIRE(testing::maxAbsDiff(glm::transpose(printed), paperCorrectedMatrix(3.0, 0.7)) == 0.0);
  // Read with column vectors, the printed matrix is affine: it shifts y instead of
  // dividing by D + sin(a) y, so it cannot make a trapezoid.
  REQUIRE(row(printed, 3) == dvec4(0, 0, 0, 3.0));
}

TEST_CASE("paper mode: eq. 13 made exact in NDC by the unit normalisation",
          "[projection][keystone]") {
  const PaperGeometry g = paperGeometry(55.0, 3.5, 2.2);
  const ProjectorModel pm(g.projector);
  const Keystone k = computeKeystone(KeystoneMode::Paper, std::nullopt, g.viewing, &pm);
  REQUIRE(k.paper);
  const PaperParameters& pp = *k.paper;
  REQUIRE_THAT(pp.D, WithinAbs(3.5, 1e-12));
  REQUIRE_THAT(pp.alpha, WithinAbs(55.0 * std::numbers::pi / 180.0, 1e-12));
  REQUIRE_THAT(pp.Dn, WithinAbs(2.0 * 3.5 / 1.6, 1e-12));
  const double Wp = 3.5 / 2.2, Hp = Wp * 768.0 / 1024.0; // projector image at distance D
  for (double qx : {-1.0, -0.3, 0.0, 0.6, 1.0})
    for (double qy : {-1.0, -0.5, 0.0, 0.4, 1.0}) {
      // Eq. 13 in metres, with y from the axis hit (the window centre here) ...
      const dvec2 xc = eq13(pp.D, pp.alpha, qx * 0.3, qy * 0.8);
      // ... is what K does in NDC, once xc is read in projector NDC.
      const dvec2 want(xc.x / (0.5 * Wp), xc.y / (0.5 * Hp));
      REQUIRE(glm::length(applyXY(k.matrix, qx, qy) - want) < 1e-12);
    }
  // Without the normalisation (D in metres against y in NDC) eq. 13 is off.
  const double sloppy = applyXY(paperCorrectedMatrix(pp.D, pp.alpha), 1.0, 1.0).x * pp.scaleX;
  REQUIRE(std::abs(sloppy - applyXY(k.matrix, 1.0, 1.0).x) > 1e-3);
}

TEST_CASE("exact lands every window point where it should, default site",
          "[projection][keystone]") {
  const SiteProjection sp = projectSite(defaultSite());
  REQUIRE(sp.keystone.mode == KeystoneMode::Exact);
  const Plane plane{sp.viewing.C, sp.viewing.n};
  double worst = 0.0;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) {
      const dvec3 Q = sp.viewing.windowPoint(dvec2(-1.0 + i / 20.0, -1.0 + j / 20.0));
      const dvec2 p = dvec2(transformPoint(sp.clipFromWorld, Q));
      const auto lit = sp.projector->litPoint(p, plane);
      REQUIRE(lit);
      worst = std::max(worst, glm::length(*lit - Q));
    }
  INFO("worst landing error " << worst << " m");
  REQUIRE(worst < 1e-9);
}

TEST_CASE("exact closes the loop through the projector for random sites",
          "[projection][keystone]") {
  std::mt19937_64 rng(1024);
  for (int trial = 0; trial < 300; ++trial) {
    const testing::RandomSetup s = testing::randomSetup(rng);
    const Viewing& v = s.viewing;
    const ProjectorModel pm(s.projector);
    const Keystone k = computeKeystone(KeystoneMode::Exact, std::nullopt, v, &pm);
    const dmat4 clipFromWorld = k.matrix * v.clipFromView * v.viewFromWorld;
    const Plane plane{v.C, v.n};
    for (int n = 0; n < 30; ++n) {
      const dvec2 q(testing::uniform(rng, -1, 1), testing::uniform(rng, -1, 1));
      const dvec3 Q = v.windowPoint(q);
      // On the window: the pixel it is drawn at lights it.
      const auto lit = pm.litPoint(dvec2(transformPoint(clipFromWorld, Q)), plane);
      REQUIRE(lit);
      INFO("trial " << trial << ", landing error " << glm::length(*lit - Q));
      REQUIRE(glm::length(*lit - Q) < 1e-9);
      // Off the window: the pixel lights the point where the eye ray through X crosses it.
      const dvec3 X = v.VP + testing::uniform(rng, 0.3, 3.0) * (Q - v.VP);
      const auto litX = pm.litPoint(dvec2(transformPoint(clipFromWorld, X)), plane);
      REQUIRE(litX);
      REQUIRE(glm::length(*litX - Q) < 1e-9);
    }
  }
}

TEST_CASE("exact equals paper for a pure vertical tilt on the optical axis",
          "[projection][keystone]") {
  for (double tilt : {0.0, 20.0, 45.0, 62.0})
    for (double throwRatio : {1.2, 2.8}) {
      const PaperGeometry g = paperGeometry(tilt, 3.85, throwRatio);
      const ProjectorModel pm(g.projector);
      const Keystone paper = computeKeystone(KeystoneMode::Paper, std::nullopt, g.viewing, &pm);
      const Keystone exact = computeKeystone(KeystoneMode::Exact, std::nullopt, g.viewing, &pm);
      REQUIRE(std::abs(paper.paper->horizontalTilt) < 1e-15);
      for (double qx = -1.0; qx <= 1.0; qx += 0.25)
        for (double qy = -1.0; qy <= 1.0; qy += 0.25) {
          INFO("tilt " << tilt << " q " << qx << ", " << qy);
          REQUIRE(glm::length(applyXY(paper.matrix, qx, qy) - applyXY(exact.matrix, qx, qy)) <
                  1e-12);
        }
    }
  // ... and differs once the tilt has a horizontal part.
  PaperGeometry g = paperGeometry(50.0, 3.85, 2.0);
  g.projector.position.x += 1.0;
  const ProjectorModel pm(g.projector);
  const Keystone paper = computeKeystone(KeystoneMode::Paper, std::nullopt, g.viewing, &pm);
  const Keystone exact = computeKeystone(KeystoneMode::Exact, std::nullopt, g.viewing, &pm);
  REQUIRE(glm::length(applyXY(paper.matrix, 1.0, 1.0) - applyXY(exact.matrix, 1.0, 1.0)) > 1e-3);
}

TEST_CASE("keystone keeps w' > 0 and depth order per pixel", "[projection][keystone]") {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 200; ++trial) {
    const testing::RandomSetup s = testing::randomSetup(rng);
    const Viewing& v = s.viewing;
    const ProjectorModel pm(s.projector);
    const dmat3 G = windowNdcFromProjectorNdc(v, pm);
    for (ZRow zRow : {ZRow::Paper, ZRow::Normalised, ZRow::NearExact}) {
      const Keystone k = computeKeystone(KeystoneMode::Exact, zRow, v, &pm);
      const dmat4 clipFromWorld = k.matrix * v.clipFromView * v.viewFromWorld;
      for (int n = 0; n < 20; ++n) {
        // A projector pixel, the window point it lights, and points along the eye ray
        // through that point, nearest first.
        const dvec2 p(testing::uniform(rng, -1, 1), testing::uniform(rng, -1, 1));
        const dvec3 qh = G * dvec3(p, 1.0);
        const dvec3 Q = v.windowPoint(dvec2(qh) / qh.z);
        double previous = -std::numeric_limits<double>::infinity();
        for (double t = 1.0; t <= v.far / v.d; t *= 1.7) {
          const dvec4 c = clipFromWorld * dvec4(v.VP + t * (Q - v.VP), 1.0);
          REQUIRE(c.w > 0.0);
          REQUIRE(glm::length(dvec2(c) / c.w - p) < 1e-9); // the same pixel all along
          const double z = c.z / c.w;
          REQUIRE(z > previous);
          previous = z;
          if (zRow != ZRow::Paper) // these rows clip nothing the frustum keeps
            REQUIRE(std::abs(z) <= 1.0 + 1e-12);
          if (zRow == ZRow::NearExact && t == 1.0) // the window is the near plane
            REQUIRE_THAT(z, WithinAbs(-1.0, 1e-12));
        }
      }
      REQUIRE(k.depth.orderingKept);
      REQUIRE(k.depth.gMin > 0.0);
      if (zRow != ZRow::Paper)
        REQUIRE_FALSE(k.depth.clipsKeptGeometry);
      if (zRow == ZRow::NearExact) {
        REQUIRE_THAT(k.depth.nearNdcMin, WithinAbs(-1.0, 1e-12));
        REQUIRE_THAT(k.depth.nearNdcMax, WithinAbs(-1.0, 1e-12));
        REQUIRE_THAT(k.depth.farNdcMax, WithinAbs(1.0, 1e-12));
      }
    }
  }
}

TEST_CASE("the paper's z row changes depth range across the image", "[projection][keystone]") {
  const PaperGeometry g = paperGeometry(62.0, 3.85, 2.8);
  const ProjectorModel pm(g.projector);
  const Keystone paper = computeKeystone(KeystoneMode::Paper, std::nullopt, g.viewing, &pm);
  // g = w'/w is about Dn = 2 D / height; z is divided by it: most of the range is lost,
  // and by different amounts at the near and far end of the table.
  REQUIRE(paper.depth.gMin > 3.0);
  REQUIRE(paper.depth.rangeUsedMax < 0.35);
  REQUIRE(paper.depth.nearNdcMax - paper.depth.nearNdcMin > 0.01);
  REQUIRE(paper.depth.effectiveNearMin < g.viewing.near);
  const Keystone exact = computeKeystone(KeystoneMode::Exact, ZRow::Paper, g.viewing, &pm);
  // With g below 1 somewhere, the paper's row pushes the near plane past -1 there:
  // geometry the frustum keeps gets clipped.
  REQUIRE(exact.depth.gMin < 1.0);
  REQUIRE(exact.depth.clipsKeptGeometry);
}

TEST_CASE("set-ups whose keystone cannot work are rejected", "[projection][keystone]") {
  auto fieldOf = [](const PaperGeometry& g, KeystoneMode mode) -> std::string {
    try {
      const ProjectorModel pm(g.projector);
      computeKeystone(mode, std::nullopt, g.viewing, &pm);
    } catch (const SetupError& e) {
      return e.field();
    }
    return "(accepted)";
  };
  PaperGeometry g = paperGeometry(50.0, 3.0, 2.0);
  REQUIRE(fieldOf(g, KeystoneMode::Exact) == "(accepted)");
  // Below the table, looking up at it: rear projection, for the exact homography only.
  PaperGeometry below = g; // the projector mirrored through the table's plane
  below.projector.position.z = 2.0 * g.viewing.C.z - g.projector.position.z;
  REQUIRE(fieldOf(below, KeystoneMode::Exact) == "(accepted)");
  REQUIRE(fieldOf(below, KeystoneMode::Paper) == "projector.position");
  REQUIRE(fieldOf(below, KeystoneMode::PaperPrinted) == "projector.position");
  // In the window plane.
  PaperGeometry inPlane = g;
  inPlane.projector.position.z = g.viewing.C.z;
  inPlane.projector.lookAt = g.viewing.C - dvec3(0.0, 0.0, 0.5);
  REQUIRE(fieldOf(inPlane, KeystoneMode::Exact) == "projector.position");
  // Looking up, away from the table.
  PaperGeometry away = g;
  away.projector.lookAt = g.projector.position + dvec3(0, 0, 1) + dvec3(0, 0.1, 0);
  REQUIRE(fieldOf(away, KeystoneMode::Exact) == "projector.look_at");
  REQUIRE(fieldOf(away, KeystoneMode::Paper) == "projector.look_at");
  // Grazing: the top of the image runs above the horizon, so w' changes sign.
  PaperGeometry grazing = paperGeometry(84.0, 3.0, 0.8);
  REQUIRE(fieldOf(grazing, KeystoneMode::Exact) == "projector.look_at");
  // No projector at all.
  REQUIRE_THROWS_AS(computeKeystone(KeystoneMode::Exact, std::nullopt, g.viewing, nullptr),
                    SetupError);
}

TEST_CASE("keystone matrices that mix z into x, y or w, or are singular, are rejected",
          "[projection][keystone]") {
  const Viewing v = paperGeometry(50.0, 3.0, 2.0).viewing;
  REQUIRE_NOTHROW(analyseKeystone(dmat4(1.0), v, "matrix"));
  dmat4 leak(1.0);
  leak[2][3] = 0.1; // z feeds w
  REQUIRE_THROWS_AS(analyseKeystone(leak, v, "matrix"), SetupError);
  dmat4 singular(1.0);
  singular[0][0] = 0.0;
  REQUIRE_THROWS_AS(analyseKeystone(singular, v, "matrix"), SetupError);
  dmat4 flipsW(1.0);
  flipsW[1][3] = 2.0; // w' = 2 y + w changes sign at y = -1/2
  REQUIRE_THROWS_AS(analyseKeystone(flipsW, v, "matrix"), SetupError);
  dmat4 reversesDepth(1.0);
  reversesDepth[2][2] = -1.0;
  REQUIRE_THROWS_AS(analyseKeystone(reversesDepth, v, "matrix"), SetupError);
}

TEST_CASE("the share of the projector's pixels where nothing is clipped as far, from g alone",
          "[projection][keystone]") {
  // Under the near-exact row z'/w' = c (z + 1) / g - 1, so NDC +1 comes from source z =
  // 2 g / c - 1; nothing is clipped as far where that is beyond the NDC z of an infinitely
  // distant point, (f + n) / (f - n): where g >= c f / (f - n). g = 1 / (G (p, 1)).z.
  const SiteProjection sp = projectSite(defaultSite());
  const Viewing& v = sp.viewing;
  const ProjectorModel& p = *sp.projector;
  REQUIRE(sp.keystone.zRow == ZRow::NearExact);
  const dmat3 G = windowNdcFromProjectorNdc(v, p);
  const double c = sp.keystone.depth.gMin;
  const int w = p.parameters().resolution.x, h = p.parameters().resolution.y;
  size_t unbounded = 0, ties = 0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const dvec2 q = p.pixelToNdc(dvec2(i + 0.5, j + 0.5));
      const double g = 1.0 / (G * dvec3(q, 1.0)).z;
      const double edge = c * v.far / (v.far - v.near);
      unbounded += g >= edge;
      ties += std::abs(g - edge) < 1e-9;
    }
  const double want = double(unbounded) / (double(w) * double(h));
  const double got = farUnboundedFraction(sp.keystone.matrix, v, p);
  REQUIRE(std::abs(got - want) <= double(ties + 1) / (double(w) * double(h)));
  REQUIRE((got > 0.3 && got < 0.7)); // about half the image on the default site
  const DepthSweep sweep = depthSweep(sp.keystone.matrix, v, p);
  REQUIRE(double(sweep.farUnbounded) / (double(w) * double(h)) == got);
}

TEST_CASE("a rolled projector: every other assumption of the paper holds, the roll is reported "
          "and the paper's matrix lands far off",
          "[projection][keystone]") {
  Site s = defaultSite();
  s.keystone = KeystoneMode::Paper;
  const ProjectorModel upright(*s.projector);
  const dvec3 o = upright.axis();
  const double roll = 5.0 * std::numbers::pi / 180.0; // the up hint turned about the axis
  const dvec3 up = upright.up();
  s.projector->upHint = std::cos(roll) * up + std::sin(roll) * glm::cross(o, up);
  const SiteProjection sp = projectSite(s);
  const PaperParameters& pp = *sp.keystone.paper;
  REQUIRE(std::abs(std::abs(pp.roll) - roll) < 1e-9);
  REQUIRE(std::abs(pp.horizontalTilt) < 1e-12);
  REQUIRE(glm::length(pp.axisHitNdc) < 1e-12);
  REQUIRE(pp.lensShift == dvec2(0.0));
  REQUIRE(std::abs(projectSite(defaultSite()).keystone.paper.value_or(PaperParameters{}).roll) <
          1e-12);
  const LandingReport land = measureLanding(sp.keystone.matrix, sp.viewing, *sp.projector);
  REQUIRE(land.maxMm > 50.0); // 5 degrees of roll: the image lands 74 mm off
  // The exact homography takes the roll in its stride.
  const Keystone exact =
      computeKeystone(KeystoneMode::Exact, std::nullopt, sp.viewing, &*sp.projector);
  REQUIRE(measureLanding(exact.matrix, sp.viewing, *sp.projector).maxMm < 1e-6);
}

TEST_CASE("rear projection: a projector behind the window lands its image, mirrored",
          "[projection][keystone]") {
  // A glass table lit from below, and the same projector mirrored above it.
  for (const double side : {-1.0, 1.0}) {
    Site s = defaultSite();
    s.keystone = KeystoneMode::Exact;
    const dvec3 c = s.viewing.window.centre;
    s.projector->position = c + dvec3(0.1, -0.4, side * 2.8);
    s.projector->lookAt = c;
    s.projector->upHint = dvec3(0.0, 1.0, 0.0);
    const SiteProjection sp = projectSite(s);
    const LandingReport land = measureLanding(sp.keystone.matrix, sp.viewing, *sp.projector);
    INFO((side < 0 ? "rear" : "front") << ": " << land.maxMm << " mm");
    REQUIRE(land.withinBound());
    REQUIRE(land.maxMm < 1e-6);
    // From behind the image is seen mirrored: the homography's orientation flips.
    const dmat3 G = windowNdcFromProjectorNdc(sp.viewing, *sp.projector);
    const double det = glm::determinant(glm::dmat2(dvec2(G[0]), dvec2(G[1])));
    REQUIRE((side < 0 ? det < 0.0 : det > 0.0));
    REQUIRE(sp.keystone.depth.gMin > 0.0); // w' > 0 over the viewport
  }
}
