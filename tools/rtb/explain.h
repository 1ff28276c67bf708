// rtb explain: the worksheet of section 3.1 for a site, as text or JSON.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include <projection/convention.h>
#include <projection/site.h>

namespace rtb {

// The text worksheet: every quantity with its equation and value, then every
// matrix as mathematics, as the GL column-major array and in the row-vector form.
// With a convention other than gl, section 5 also gives the frustum, K and clipFromWorld
// in it (projection/convention.h).
std::string explainText(const projection::SiteProjection& sp,
                        projection::Convention convention = projection::Convention::GL);

// The same as JSON; the keys are listed in docs/projection.md.
// "convention", and clip_from_world (with "frustum_in_convention", "keystone_in_convention")
// in that convention.
nlohmann::ordered_json explainJson(const projection::SiteProjection& sp,
                                   projection::Convention convention = projection::Convention::GL);

} // namespace rtb
