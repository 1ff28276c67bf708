// Depth conventions (projection/convention.h): points pushed along the eye's rays through
// the default site's matrices in each convention land where the convention says.
#include <catch2/catch.hpp>

#include <projection/convention.h>
#include <projection/site.h>

using namespace projection;

namespace {

dvec3 ndc(const dmat4& m, const dvec3& x) {
  const dvec4 c = m * dvec4(x, 1.0);
  REQUIRE(c.w > 0.0);
  return dvec3(c) / c.w;
}

} // namespace

TEST_CASE("each convention puts near and far where it says, keeps x and y, and orders depth",
          "[projection][convention]") {
  for (ZRow zRow : {ZRow::Paper, ZRow::Normalised, ZRow::NearExact}) {
    Site site = defaultSite();
    site.zRow = zRow;
    const SiteProjection sp = projectSite(site);
    const Viewing& v = sp.viewing;
    for (Convention c :
         {Convention::GL, Convention::D3D, Convention::Vulkan, Convention::ReversedZ}) {
      INFO(toString(zRow) << " in " << toString(c));
      const ConventionMatrices m = inConvention(sp, c);
      REQUIRE(parseConvention(toString(c)) == c);
      const double lo = std::min(m.nearNdc, m.farNdc), hi = std::max(m.nearNdc, m.farNdc);
      for (double qx = -1.0; qx <= 1.0; qx += 0.25)
        for (double qy = -1.0; qy <= 1.0; qy += 0.25) {
          const dvec3 onWindow = v.C + qx * 0.5 * v.width * v.h + qy * 0.5 * v.height * v.u;
          double last = 0.0;
          for (int k = 0; k <= 20; ++k) {
            const double depth = v.near + (v.far - v.near) * k / 20.0; // along -n from the eye
            const dvec3 x = v.VP + (depth / v.d) * (onWindow - v.VP);
            const dvec3 gl = ndc(sp.clipFromWorld, x), got = ndc(m.clipFromWorld, x);
            REQUIRE(std::abs(got.x - gl.x) < 1e-12);
            REQUIRE(std::abs(got.y - (m.yDown ? -gl.y : gl.y)) < 1e-12);
            if (zRow != ZRow::Paper) { // these rows clip nothing the frustum keeps
              REQUIRE(got.z >= lo - 1e-12);
              REQUIRE(got.z <= hi + 1e-12);
            }
            if (k == 0 && zRow == ZRow::NearExact) // the near plane exactly where it belongs
              REQUIRE(std::abs(got.z - m.nearNdc) < 1e-12);
            if (k > 0) { // farther is deeper: larger z, or smaller reversed
              if (m.farNdc > m.nearNdc)
                REQUIRE(got.z > last);
              else
                REQUIRE(got.z < last);
            }
            last = got.z;
          }
        }
      if (c == Convention::GL)
        REQUIRE(m.clipFromWorld == sp.clipFromWorld);
    }
  }
  REQUIRE_FALSE(parseConvention("opengl"));
}
