// The projector model: pixels, NDC, lens and the points it lights.
#include <numbers>

#include <catch2/catch.hpp>

#include <projection/errors.h>
#include <projection/projector.h>

#include "projection/test_sites.h"

using namespace projection;
using Catch::Matchers::WithinAbs;

namespace {

Projector straightDown() {
  Projector p;
  p.position = dvec3(0, 0, 3);
  p.lookAt = dvec3(0, 0, 0);
  p.upHint = dvec3(0, 1, 0);
  p.throwRatio = 1.5;
  p.resolution = glm::ivec2(1024, 768);
  return p;
}

} // namespace

TEST_CASE("projector pixels and NDC", "[projection][projector]") {
  const ProjectorModel pm(straightDown());
  REQUIRE(pm.pixelToNdc(dvec2(0, 0)) == dvec2(-1, -1));
  REQUIRE(pm.pixelToNdc(dvec2(1024, 768)) == dvec2(1, 1));
  REQUIRE(pm.pixelToNdc(dvec2(512, 384)) == dvec2(0, 0));
  REQUIRE(pm.pixelToNdc(dvec2(0.5, 0.5)) == dvec2(-1.0 + 1.0 / 1024, -1.0 + 1.0 / 768));
  const dvec2 px(123.25, 700.5);
  REQUIRE(glm::length(pm.ndcToPixel(pm.pixelToNdc(px)) - px) < 1e-12);
}

TEST_CASE("throw ratio, aspect and frame of a projector looking straight down",
          "[projection][projector]") {
  const ProjectorModel pm(straightDown());
  // Looking down -z with up_hint +y: right = a x up = (0,0,-1) x (0,1,0) = +x.
  REQUIRE(glm::length(pm.right() - dvec3(1, 0, 0)) < 1e-15);
  REQUIRE(glm::length(pm.up() - dvec3(0, 1, 0)) < 1e-15);
  const Plane floor{dvec3(0), dvec3(0, 0, 1)};
  // At a throw of 3 m the image is 3 / 1.5 = 2 m wide and 2 * 768 / 1024 = 1.5 m high.
  REQUIRE(glm::length(*pm.litPoint(dvec2(1, 0), floor) - dvec3(1.0, 0, 0)) < 1e-15);
  REQUIRE(glm::length(*pm.litPoint(dvec2(-1, 1), floor) - dvec3(-1.0, 0.75, 0)) < 1e-15);
  const FieldOfView f = pm.fieldOfView();
  REQUIRE_THAT(f.horizontal,
               WithinAbs(2.0 * std::atan(1.0 / 3.0) * 180.0 / std::numbers::pi, 1e-12));
  REQUIRE_THAT(f.vertical, WithinAbs(2.0 * std::atan(0.25) * 180.0 / std::numbers::pi, 1e-12));
}

TEST_CASE("lens shift moves the image off the optical axis", "[projection][projector]") {
  Projector p = straightDown();
  p.lensShift = dvec2(0.0, 0.5); // bottom edge on the axis
  const ProjectorModel pm(p);
  REQUIRE(glm::length(pm.rayDirection(dvec2(0, -1)) - pm.axis()) < 1e-15);
  const Plane floor{dvec3(0), dvec3(0, 0, 1)};
  REQUIRE(glm::length(*pm.litPoint(dvec2(0, 0), floor) - dvec3(0, 0.75, 0)) < 1e-15);
  const FieldOfView f = pm.fieldOfView();
  REQUIRE_THAT(f.bottom, WithinAbs(0.0, 1e-12));
  REQUIRE_THAT(f.top, WithinAbs(std::atan(0.5) * 180.0 / std::numbers::pi, 1e-12));
}

TEST_CASE("lit point and the NDC through it are inverse", "[projection][projector]") {
  std::mt19937_64 rng(768);
  for (int trial = 0; trial < 200; ++trial) {
    const testing::RandomSetup s = testing::randomSetup(rng);
    const ProjectorModel pm(s.projector);
    const Plane plane{s.viewing.C, s.viewing.n};
    for (int k = 0; k < 20; ++k) {
      const dvec2 ndc(testing::uniform(rng, -1, 1), testing::uniform(rng, -1, 1));
      const auto lit = pm.litPoint(ndc, plane);
      REQUIRE(lit);
      REQUIRE(std::abs(glm::dot(*lit - plane.point, plane.normal)) < 1e-9);
      const auto back = pm.ndcThrough(*lit);
      REQUIRE(back);
      REQUIRE(glm::length(*back - ndc) < 1e-9);
    }
  }
}

TEST_CASE("projector set-ups that cannot work are rejected", "[projection][projector]") {
  auto fieldOf = [](const Projector& p) -> std::string {
    try {
      ProjectorModel pm(p);
    } catch (const SetupError& e) {
      return e.field();
    }
    return "(accepted)";
  };
  Projector p = straightDown();
  REQUIRE(fieldOf(p) == "(accepted)");
  p.upHint = dvec3(0, 0, 1); // along the axis
  REQUIRE(fieldOf(p) == "projector.up_hint");
  p = straightDown();
  p.lookAt = p.position;
  REQUIRE(fieldOf(p) == "projector.look_at");
  p = straightDown();
  p.throwRatio = 0.0;
  REQUIRE(fieldOf(p) == "projector.throw_ratio");
  p = straightDown();
  p.resolution = glm::ivec2(0, 768);
  REQUIRE(fieldOf(p) == "projector.resolution");
  p.resolution = glm::ivec2(1024, kMaxResolution + 1);
  REQUIRE(fieldOf(p) == "projector.resolution");
}
