// libFuzzer target for site files, and the property that holds for every site the parser
// accepts: projectSite either refuses it with an InputError or derives matrices whose
// every number is finite, and `rtb explain --json` of it holds no NaN or infinity (null
// only where a distance is unbounded, as documented).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>
#include <rtb/explain.h>

#include <projection/errors.h>
#include <projection/site.h>

namespace {

void requireFinite(const nlohmann::ordered_json& j) {
  if (j.is_number_float() && !std::isfinite(j.get<double>()))
    std::abort();
  if (j.is_structured())
    for (const auto& item : j)
      requireFinite(item);
}

void requireFinite(const projection::dmat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r]))
        std::abort();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const projection::SiteProjection sp =
        projection::projectSite(projection::parseSite(text, "fuzz.toml"));
    requireFinite(sp.clipFromWorld);
    requireFinite(sp.keystone.matrix);
    requireFinite(rtb::explainJson(sp));
    (void)rtb::explainText(sp);
  } catch (const projection::InputError& e) {
    for (const char* c = e.what(); *c; ++c)
      if (static_cast<unsigned char>(*c) < 0x20)
        std::abort();
  }
  return 0;
}
