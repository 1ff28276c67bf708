// The virtual projector's closed loop: a dot pattern drawn by our rasteriser through a
// keystone matrix, thrown onto the table by the projector model, found again.
#include <numbers>

#include <catch2/catch.hpp>

#include <projection/keystone.h>
#include <projection/site.h>
#include <scene/virtual_projector.h>

using namespace projection;

namespace {

struct Loop {
  scene::GrayImage frame, window;
  scene::PatternMeasure measure;
};

Loop closeLoop(const SiteProjection& sp, const dmat4& K, const scene::PatternMesh& pattern) {
  const Viewing& v = sp.viewing;
  const ProjectorModel& p = *sp.projector;
  Loop l;
  const dmat4 drawK = withZRow(K, ZRow::NearExact, v, "test");
  l.frame = scene::renderFrame(pattern.mesh, drawK * v.clipFromView * v.viewFromWorld,
                               p.parameters().resolution);
  l.window = scene::simulateWindow(l.frame, v, p, 1024, 2731);
  l.measure = scene::measurePattern(l.window, pattern, K, v, p);
  return l;
}

} // namespace

TEST_CASE("the dot pattern: equidistant, centred, a margin of a spacing", "[scene][keystone]") {
  const SiteProjection sp = projectSite(defaultSite());
  const scene::PatternMesh pm = scene::dotPattern(sp.viewing);
  CHECK(pm.columns == 7); // 600 mm / 75 mm - 1
  CHECK(pm.rows == 20);   // 1600 mm / 75 mm - 1
  CHECK(pm.dots.size() == 140);
  CHECK(pm.spacing == Approx(0.075));
  CHECK(pm.radius == Approx(0.015));
  // Neighbours one spacing apart on the window, the grid centred on it.
  const double sx = pm.spacing / (0.5 * sp.viewing.width);
  CHECK(pm.dots[1].x - pm.dots[0].x == Approx(sx).epsilon(1e-3));
  // Centred, up to where the eye sees discs 1e-4 d behind the plane: 1e-4 of their
  // distance from the eye's foot P, towards it.
  CHECK(pm.dots.front().x == Approx(-pm.dots.back().x).margin(1e-3));
  CHECK(pm.dots.front().y == Approx(-pm.dots.back().y).margin(1e-3));
  const dvec2 foot = sp.viewing.windowNdc(sp.viewing.P);
  const dvec2 nominal(-3 * sx, -9.5 * pm.spacing / (0.5 * sp.viewing.height));
  const double k = sp.viewing.d / (sp.viewing.d * (1.0 + 1e-4));
  CHECK(glm::length(pm.dots.front() - (foot + (nominal - foot) * k)) < 1e-9);
}

TEST_CASE("the frame holds each dot's coverage: its sum is the dot's area in pixels",
          "[scene][keystone]") {
  // Undistorted, straight on: the frame is the window, a dot is a disc of known size.
  const SiteProjection sp = projectSite(defaultSite());
  const Viewing& v = sp.viewing;
  const scene::PatternMesh pm = scene::dotPattern(v);
  const glm::ivec2 res(300, 800); // 2 px per mm on the 600 x 1600 mm window
  const scene::GrayImage f = scene::renderFrame(pm.mesh, v.clipFromView * v.viewFromWorld, res);
  double sum = 0.0;
  for (float x : f.values)
    sum += x;
  const double discPixels = std::numbers::pi * std::pow(pm.radius * 1e3 / 2.0, 2.0);
  CHECK(sum == Approx(discPixels * 140).epsilon(0.01));
}

TEST_CASE("exact: the dots land where they belong, equidistant and in straight lines",
          "[scene][keystone]") {
  const SiteProjection sp = projectSite(defaultSite());
  const scene::PatternMesh pattern = scene::dotPattern(sp.viewing);
  const Loop l = closeLoop(sp, sp.keystone.matrix, pattern);
  const scene::PatternMeasure& m = l.measure;
  INFO("max " << m.maxMm << " mm, " << m.maxPx << " px, spacing " << m.spacingMaxDeviationMm
              << " mm, straightness " << m.straightnessMm << " mm");
  CHECK(m.missing == 0);
  CHECK(m.maxMm < 0.2 * kLandingBoundMm);
  CHECK(m.maxPx < 0.4 * kLandingBoundPx);
  CHECK(m.spacingMaxDeviationMm < 0.2);
  CHECK(m.straightnessMm < 0.1);
}

TEST_CASE("the closed loop catches a wrong matrix and the printed one", "[scene][keystone]") {
  const SiteProjection sp = projectSite(defaultSite());
  const Viewing& v = sp.viewing;
  const ProjectorModel& p = *sp.projector;
  const scene::PatternMesh pattern = scene::dotPattern(v);
  // 0.2 degree of image rotation: the dots move by up to about 3 mm.
  const double a = 0.2 * std::numbers::pi / 180.0;
  const dmat4 R =
      mat4FromRows(dvec4(std::cos(a), -std::sin(a), 0, 0), dvec4(std::sin(a), std::cos(a), 0, 0),
                   dvec4(0, 0, 1, 0), dvec4(0, 0, 0, 1));
  const Loop rotated = closeLoop(sp, R * sp.keystone.matrix, pattern);
  CHECK(rotated.measure.missing == 0);
  CHECK(rotated.measure.maxMm > 2.0);
  CHECK(rotated.measure.maxMm < 4.0);

  const dmat4 printed = computeKeystone(KeystoneMode::PaperPrinted, std::nullopt, v, &p).matrix;
  const Loop off = closeLoop(sp, printed, pattern);
  CHECK(off.measure.missing > 0);
  CHECK(off.measure.maxMm > 100.0);
  CHECK(off.measure.spacingMaxDeviationMm > 10.0);
}
