#include <projection/convention.h>
#include <projection/keystone.h>

namespace projection {

std::string_view toString(Convention c) {
  switch (c) {
  case Convention::GL:
    return "gl";
  case Convention::D3D:
    return "d3d";
  case Convention::Vulkan:
    return "vulkan";
  case Convention::ReversedZ:
    return "reversed-z";
  }
  return "?";
}

std::optional<Convention> parseConvention(std::string_view s) {
  for (Convention c : {Convention::GL, Convention::D3D, Convention::Vulkan, Convention::ReversedZ})
    if (s == toString(c))
      return c;
  return std::nullopt;
}

ConventionMatrices inConvention(const SiteProjection& sp, Convention c) {
  ConventionMatrices m;
  m.convention = c;
  const Viewing& v = sp.viewing;
  const dmat4& K = sp.keystone.matrix;
  if (c == Convention::GL) {
    m.frustum = v.clipFromView;
    m.keystone = K;
    m.clipFromWorld = sp.clipFromWorld;
    return m;
  }
  const bool reversed = c == Convention::ReversedZ;
  m.nearNdc = reversed ? 1.0 : 0.0;
  m.farNdc = reversed ? 0.0 : 1.0;
  m.yDown = c == Convention::Vulkan;
  // The frustum's depth into the convention's range: z' = (z + w) / 2, or (w - z) / 2.
  dmat4 depth(1.0);
  setRow(depth, 2, reversed ? dvec4(0.0, 0.0, -0.5, 0.5) : dvec4(0.0, 0.0, 0.5, 0.5));
  m.frustum = depth * v.clipFromView;
  // K's z row again for that range; c = min g over the viewport (the paper's row [0 0 1 0]
  // measures it).
  dmat4 k = K;
  const ZRow zRow = sp.keystone.mode == KeystoneMode::None ? ZRow::Paper : sp.keystone.zRow;
  const dvec4 wRow = row(K, 3);
  if (zRow == ZRow::Paper) {
    setRow(k, 2, dvec4(0.0, 0.0, 1.0, 0.0));
  } else {
    dmat4 paperRow = K;
    setRow(paperRow, 2, dvec4(0.0, 0.0, 1.0, 0.0));
    const double cMin = analyseKeystone(paperRow, v, "projector.keystone").gMin;
    if (zRow == ZRow::NearExact && reversed) // near (z = w) stays at 1: z' = c (z - w) + w'
      setRow(k, 2, cMin * dvec4(0.0, 0.0, 1.0, -1.0) + wRow);
    else // [0 0 c 0]: in [0, 1] the near plane (0) stays exact and nothing is clipped
      setRow(k, 2, dvec4(0.0, 0.0, cMin, 0.0));
  }
  if (m.yDown) {
    dmat4 flip(1.0);
    flip[1][1] = -1.0;
    k = flip * k;
  }
  m.keystone = k;
  m.clipFromWorld = m.keystone * m.frustum * v.viewFromWorld;
  return m;
}

} // namespace projection
