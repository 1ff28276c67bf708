// Equivalence with Kooima's generalised perspective projection ("Generalized
// Perspective Projection", 2008), written here independently of projection/.
#include <catch2/catch.hpp>

#include <projection/viewing.h>

#include "projection/test_sites.h"

using namespace projection;

namespace {

// Kooima's formulation: screen corners pa (lower left), pb (lower right), pc (upper
// left), eye pe; returns P * M^T * T(-pe) with P = glFrustum at distance n.
dmat4 kooima(const dvec3& pa, const dvec3& pb, const dvec3& pc, const dvec3& pe, double n,
             double f) {
  const dvec3 vr = glm::normalize(pb - pa);
  const dvec3 vu = glm::normalize(pc - pa);
  const dvec3 vn = glm::normalize(glm::cross(vr, vu));
  const dvec3 va = pa - pe, vb = pb - pe, vc = pc - pe;
  const double dist = -glm::dot(va, vn);
  const double l = glm::dot(vr, va) * n / dist;
  const double r = glm::dot(vr, vb) * n / dist;
  const double b = glm::dot(vu, va) * n / dist;
  const double t = glm::dot(vu, vc) * n / dist;
  dmat4 P(0.0); // glFrustum, written out column by column (GLM is column-major)
  P[0][0] = 2.0 * n / (r - l);
  P[1][1] = 2.0 * n / (t - b);
  P[2][0] = (r + l) / (r - l);
  P[2][1] = (t + b) / (t - b);
  P[2][2] = -(f + n) / (f - n);
  P[2][3] = -1.0;
  P[3][2] = -2.0 * f * n / (f - n);
  dmat4 Mt(1.0); // rows vr, vu, vn
  for (int c = 0; c < 3; ++c) {
    Mt[c][0] = vr[c];
    Mt[c][1] = vu[c];
    Mt[c][2] = vn[c];
  }
  dmat4 T(1.0);
  T[3] = dvec4(-pe, 1.0);
  return P * Mt * T;
}

} // namespace

TEST_CASE("frustum and T equal Kooima's generalised perspective projection",
          "[projection][viewing]") {
  std::mt19937_64 rng(2008);
  for (int trial = 0; trial < 1000; ++trial) {
    ViewingInput in = testing::randomViewing(rng);
    if (trial % 2 == 1)
      in.nearDistance = testing::uniform(rng, 0.01, 1.0);
    const Viewing v = computeViewing(in);
    // Kooima gets only the corners, the eye and the clip distances.
    const dvec3 hw =
        0.5 * in.window.width * glm::normalize(glm::cross(in.window.up, in.window.normal));
    const dvec3 hu = 0.5 * in.window.height * glm::normalize(in.window.up);
    const dvec3 pa = in.window.centre - hw - hu, pb = in.window.centre + hw - hu,
                pc = in.window.centre - hw + hu;
    const double n = in.nearDistance.value_or(v.d);
    const dmat4 want = kooima(pa, pb, pc, in.eye, n, v.d + in.farDistance);
    const dmat4 got = v.clipFromView * v.viewFromWorld;
    double scale = 0.0;
    for (int c = 0; c < 4; ++c)
      scale = std::max(scale, std::abs(want[c][0]) + std::abs(want[c][1]) + std::abs(want[c][2]));
    INFO("trial " << trial);
    REQUIRE(testing::maxAbsDiff(got, want) <= 1e-12 * scale);
  }
}
