// Depth and clip conventions (rtb explain --convention): the same projection written for an
// API whose NDC depth runs otherwise than OpenGL's [-1, 1] from near to far.
//
//   gl          near -1, far +1, y up (the paper's, and the testbed's own)
//   d3d         near  0, far  1, y up
//   vulkan      near  0, far  1, y down (its framebuffer's rows run top-down)
//   reversed-z  near  1, far  0, y up (floating-point depth's best precision far away)
//
// The frustum's depth is remapped after glFrustum (z' = (z + w) / 2, or (w - z) / 2 reversed)
// and the keystone's z row is made again for that range (docs/projection.md, 3.4): in [0, 1]
// the normalised row [0 0 c 0] already keeps the near plane exact (0 stays 0) and clips
// nothing, so the near-exact row is that one; reversed, the near plane is 1 and keeping it
// needs a row of its own, c [0 0 1 -1] + (w' row): z'/w' = 1 - c (1 - z) / g. The x, y and w
// rows of K do not change (Vulkan's y is flipped after K).
#pragma once

#include <optional>
#include <string_view>

#include <projection/matrix.h>
#include <projection/site.h>

namespace projection {

enum class Convention { GL, D3D, Vulkan, ReversedZ };
std::string_view toString(Convention c);
std::optional<Convention> parseConvention(std::string_view s);

struct ConventionMatrices {
  Convention convention = Convention::GL;
  double nearNdc = -1.0, farNdc = 1.0; // where the frustum's near and far planes lie in NDC z
  bool yDown = false;
  dmat4 frustum{1.0};       // the frustum with its depth remapped
  dmat4 keystone{1.0};      // K with its z row for the convention (and Vulkan's y flip)
  dmat4 clipFromWorld{1.0}; // keystone * frustum * T
};

// The site's matrices in a convention; gl gives the site's own.
ConventionMatrices inConvention(const SiteProjection& sp, Convention c);

} // namespace projection
