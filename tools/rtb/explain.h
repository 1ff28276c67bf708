// rtb explain: the worksheet of section 3.1 for a site, as text or JSON.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include <projection/site.h>

namespace rtb {

// The text worksheet: every quantity with its equation and value, then every
// matrix as mathematics, as the GL column-major array and in the row-vector form.
std::string explainText(const projection::SiteProjection& sp);

// The same as JSON; the keys are listed in docs/projection.md.
nlohmann::ordered_json explainJson(const projection::SiteProjection& sp);

} // namespace rtb
