// Heat maps: scalar fields and landing errors as pictures (rtb keystone writes them).
// Colours run dark blue (0) -> cyan -> yellow -> red (1). Fields and pictures (RGBA8) are
// rows bottom-up (GL window coordinates), as scene/image_io.h writes them.
#pragma once

#include <cstdint>
#include <vector>

#include <projection/matrix.h>
#include <projection/projector.h>
#include <projection/viewing.h>

namespace scene {

// The ramp's colour at t (clamped to [0, 1]) into px[0..3], alpha 255.
void rampColour(double t, uint8_t* px);

// `values` (width x height, rows bottom-up) from lo (blue) to hi (red); white where a
// value is not finite (no limit on that side); one colour when the field is constant up
// to rounding.
std::vector<uint8_t> heatMap(const std::vector<double>& values, int width, int height, double lo,
                             double hi);

// The landing error of K over a width x height grid of the window, 0 mm blue to `scaleMm`
// red; black where the projector cannot reach, magenta where K draws off its image.
std::vector<uint8_t> landingErrorMap(const projection::dmat4& K, const projection::Viewing& v,
                                     const projection::ProjectorModel& p, int width, int height,
                                     double scaleMm);

} // namespace scene
