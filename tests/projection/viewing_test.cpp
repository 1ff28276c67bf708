// Section 3.1: the window-on-world viewing metaphor, by hand and by invariant.
#include <catch2/catch.hpp>

#include <projection/errors.h>
#include <projection/viewing.h>

#include "projection/test_sites.h"

using namespace projection;
using Catch::Matchers::WithinAbs;

namespace {

ViewingInput tableWindow(dvec3 eye) {
  ViewingInput in;
  in.window = Window{dvec3(0.0, 0.0, 0.8), dvec3(0.0, 0.0, 1.0), dvec3(0.0, 1.0, 0.0), 0.6, 1.6};
  in.eye = eye;
  in.farDistance = 10.0;
  return in;
}

void requireVec(const dvec3& got, const dvec3& want, double tol = 1e-12) {
  INFO("got (" << got.x << ", " << got.y << ", " << got.z << "), want (" << want.x << ", " << want.y
               << ", " << want.z << ")");
  REQUIRE(glm::length(got - want) <= tol);
}

} // namespace

TEST_CASE("on-axis eye gives a symmetric frustum", "[projection][viewing]") {
  const Viewing v = computeViewing(tableWindow(dvec3(0.0, 0.0, 2.8)));
  requireVec(v.h, dvec3(1, 0, 0));
  REQUIRE_THAT(v.d, WithinAbs(2.0, 1e-15));
  requireVec(v.P, dvec3(0, 0, 0.8));
  REQUIRE_THAT(v.left, WithinAbs(-0.3, 1e-15));
  REQUIRE_THAT(v.right, WithinAbs(0.3, 1e-15));
  REQUIRE_THAT(v.bottom, WithinAbs(-0.8, 1e-15));
  REQUIRE_THAT(v.top, WithinAbs(0.8, 1e-15));
  REQUIRE(v.near == v.d);
  REQUIRE_THAT(v.far, WithinAbs(12.0, 1e-15));
  // Symmetric: no shear terms in glFrustum.
  REQUIRE(row(v.clipFromView, 0).z == 0.0);
  REQUIRE(row(v.clipFromView, 1).z == 0.0);
  REQUIRE_THAT(row(v.clipFromView, 0).x, WithinAbs(2.0 * 2.0 / 0.6, 1e-12));
  REQUIRE_THAT(row(v.clipFromView, 1).y, WithinAbs(2.0 * 2.0 / 1.6, 1e-12));
  // T only translates the eye to the origin (h, u, n are the world axes here).
  const dmat4 T =
      mat4FromRows(dvec4(1, 0, 0, 0), dvec4(0, 1, 0, 0), dvec4(0, 0, 1, -2.8), dvec4(0, 0, 0, 1));
  REQUIRE(testing::maxAbsDiff(v.viewFromWorld, T) < 1e-15);
}

TEST_CASE("off-axis eye over the table, worked by hand", "[projection][viewing]") {
  // Eye 0.8 m to the side, 2.5 m towards the stairs, 2.5 m above the table top.
  const Viewing v = computeViewing(tableWindow(dvec3(0.8, -2.5, 3.3)));
  REQUIRE_THAT(v.d, WithinAbs(2.5, 1e-15));
  requireVec(v.P, dvec3(0.8, -2.5, 0.8));
  requireVec(v.C1, dvec3(-0.3, -0.8, 0.8));
  requireVec(v.C2, dvec3(0.3, -0.8, 0.8));
  requireVec(v.C3, dvec3(-0.3, 0.8, 0.8));
  REQUIRE_THAT(v.left, WithinAbs(-1.1, 1e-15));  // -0.3 - 0.8
  REQUIRE_THAT(v.right, WithinAbs(-0.5, 1e-15)); //  0.3 - 0.8
  REQUIRE_THAT(v.bottom, WithinAbs(1.7, 1e-15)); // -0.8 + 2.5
  REQUIRE_THAT(v.top, WithinAbs(3.3, 1e-15));    //  0.8 + 2.5
  // glFrustum(-1.1, -0.5, 1.7, 3.3, 2.5, 12.5), entry by entry.
  const dmat4 F =
      mat4FromRows(dvec4(5.0 / 0.6, 0, -1.6 / 0.6, 0), dvec4(0, 5.0 / 1.6, 5.0 / 1.6, 0),
                   dvec4(0, 0, -15.0 / 10.0, -62.5 / 10.0), dvec4(0, 0, -1, 0));
  REQUIRE(testing::maxAbsDiff(v.clipFromView, F) < 1e-12);
}

TEST_CASE("off-axis eye before a wall, worked by hand", "[projection][viewing]") {
  // A 2 m x 1 m window on a wall facing -y, up = z: h = z x (-y) = +x.
  ViewingInput in;
  in.window = Window{dvec3(0, 0, 1.5), dvec3(0, -1, 0), dvec3(0, 0, 1), 2.0, 1.0};
  in.eye = dvec3(0.2, -3.0, 1.5);
  in.farDistance = 5.0;
  const Viewing v = computeViewing(in);
  requireVec(v.h, dvec3(1, 0, 0));
  REQUIRE_THAT(v.d, WithinAbs(3.0, 1e-15));
  requireVec(v.P, dvec3(0.2, 0, 1.5));
  REQUIRE_THAT(v.left, WithinAbs(-1.2, 1e-15));
  REQUIRE_THAT(v.right, WithinAbs(0.8, 1e-15));
  REQUIRE_THAT(v.bottom, WithinAbs(-0.5, 1e-15));
  REQUIRE_THAT(v.top, WithinAbs(0.5, 1e-15));
  // T maps the eye to the origin and the window normal to +z: the window centre
  // lies 3 m down the -z axis, 0.2 m to the left.
  requireVec(transformPoint(v.viewFromWorld, in.eye), dvec3(0.0));
  requireVec(transformPoint(v.viewFromWorld, in.window.centre), dvec3(-0.2, 0.0, -3.0));
}

TEST_CASE("orthoscopic invariant for random windows and eyes", "[projection][viewing]") {
  std::mt19937_64 rng(20021);
  for (int trial = 0; trial < 500; ++trial) {
    const ViewingInput in = testing::randomViewing(rng);
    const Viewing v = computeViewing(in);
    const dmat4 clipFromWorld = v.clipFromView * v.viewFromWorld;
    for (int k = 0; k < 20; ++k) {
      // A point on the window plane maps to its own window coordinates, at the near plane.
      const dvec2 q(testing::uniform(rng, -1.5, 1.5), testing::uniform(rng, -1.5, 1.5));
      const dvec3 ndc = transformPoint(clipFromWorld, v.windowPoint(q));
      REQUIRE(glm::length(dvec2(ndc) - q) < 1e-10);
      REQUIRE_THAT(ndc.z, WithinAbs(-1.0, 1e-10));
      // A point off the plane maps to where the ray from the eye through it crosses the plane.
      const double t = testing::uniform(rng, 0.2, 4.0);
      const dvec3 X = v.VP + t * (v.windowPoint(q) - v.VP);
      const dvec3 ndcX = transformPoint(clipFromWorld, X);
      REQUIRE(glm::length(dvec2(ndcX) - q) < 1e-9);
    }
  }
}

TEST_CASE("explicit near distance keeps the pyramid and moves the near plane",
          "[projection][viewing]") {
  ViewingInput in = tableWindow(dvec3(0.8, -2.5, 3.3));
  in.nearDistance = 0.5;
  const Viewing v = computeViewing(in);
  REQUIRE(v.explicitNear);
  REQUIRE(v.near == 0.5);
  REQUIRE_THAT(v.nearLeft, WithinAbs(-1.1 * 0.5 / 2.5, 1e-15));
  REQUIRE_THAT(v.nearTop, WithinAbs(3.3 * 0.5 / 2.5, 1e-15));
  const dmat4 clipFromWorld = v.clipFromView * v.viewFromWorld;
  // Window points still land on their window coordinates, now inside the depth range.
  const dvec3 ndc = transformPoint(clipFromWorld, v.windowPoint(dvec2(0.25, -0.5)));
  REQUIRE(glm::length(dvec2(ndc) - dvec2(0.25, -0.5)) < 1e-12);
  REQUIRE(ndc.z > -1.0);
  // A point half way between the eye and the table, 1.25 m in front of it, is visible.
  const dvec3 mid = transformPoint(clipFromWorld, 0.5 * (v.VP + v.C));
  REQUIRE(mid.z > -1.0);
  REQUIRE(mid.z < 1.0);
}

TEST_CASE("degenerate set-ups name the field at fault", "[projection][viewing]") {
  auto fieldOf = [](const ViewingInput& in) -> std::string {
    try {
      computeViewing(in);
    } catch (const SetupError& e) {
      return e.field();
    }
    return "(accepted)";
  };
  const ViewingInput good = tableWindow(dvec3(0.8, -2.5, 3.3));
  REQUIRE(fieldOf(good) == "(accepted)");
  ViewingInput in = good;
  in.eye.z = 0.8; // on the window plane
  REQUIRE(fieldOf(in) == "viewer.eye");
  in.eye.z = 0.2; // behind it
  REQUIRE(fieldOf(in) == "viewer.eye");
  in = good;
  in.window.up = dvec3(0, 1, 0.01);
  REQUIRE(fieldOf(in) == "window.up");
  in.window.up = dvec3(0);
  REQUIRE(fieldOf(in) == "window.up");
  in = good;
  in.window.normal = dvec3(0);
  REQUIRE(fieldOf(in) == "window.normal");
  in = good;
  in.window.width = 0.0;
  REQUIRE(fieldOf(in) == "window.width");
  in = good;
  in.window.height = -1.0;
  REQUIRE(fieldOf(in) == "window.height");
  in = good;
  in.farDistance = 0.0;
  REQUIRE(fieldOf(in) == "frustum.far");
  in = good;
  in.nearDistance = 0.0;
  REQUIRE(fieldOf(in) == "frustum.near");
  in.nearDistance = 12.5; // = d + far
  REQUIRE(fieldOf(in) == "frustum.near");
  in = good;
  in.window.centre.x = std::nan("");
  REQUIRE(fieldOf(in) == "window.centre");
}
