// The oracles' own composition of the projection library's public values (never the
// rasteriser's product): keystone * glFrustum(l, r, b, t, near, far) * T.
#pragma once

#include <projection/site.h>

namespace reference::detail {

inline glm::dmat4 clipFromWorld(const projection::SiteProjection& sp) {
  const projection::Viewing& v = sp.viewing;
  return sp.keystone.matrix *
         projection::frustumMatrix(v.nearLeft, v.nearRight, v.nearBottom, v.nearTop, v.near,
                                   v.far) *
         v.viewFromWorld;
}

} // namespace reference::detail
