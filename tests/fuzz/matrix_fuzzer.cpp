// libFuzzer target for matrix files (rtb keystone --matrix): a matrix the reader accepts
// has finite entries within the bound; checked against the default site it is refused as
// a SetupError or gives a landing report without NaN.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <projection/errors.h>
#include <projection/keystone.h>
#include <projection/landing.h>
#include <projection/matrix_file.h>
#include <projection/site.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const projection::SiteProjection sp = projection::projectSite(projection::defaultSite());
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const projection::dmat4 K = projection::parseMatrixJson(text, "fuzz.json");
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        if (!std::isfinite(K[c][r]) || std::abs(K[c][r]) > projection::kMaxMatrixEntry)
          std::abort();
    try {
      projection::analyseKeystone(K, sp.viewing, "matrix");
      const projection::LandingReport l = projection::measureLanding(K, sp.viewing, *sp.projector);
      if (std::isnan(l.maxMm) || std::isnan(l.meanMm) || std::isnan(l.maxPx))
        std::abort();
    } catch (const projection::SetupError&) {
    }
  } catch (const projection::InputError& e) {
    for (const char* c = e.what(); *c; ++c)
      if (static_cast<unsigned char>(*c) < 0x20)
        std::abort();
  }
  return 0;
}
