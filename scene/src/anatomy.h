// What the scan's anatomy tells the rest of the scene library (private to it).
#pragma once

#include <glm/glm.hpp>

namespace scene {

// The linen's bands at a point near its surface: how many layers of band cover it (two
// spiral layers, each 1 or, where its bands overlap, 2), the distance along the body
// axis (metres) to the nearest edge of the outer layer's bands, and the outer band's
// coordinate across its turns (metres; the threads run along it).
struct LinenBands {
  int layers = 0;
  double edge = 0.0;
  double along = 0.0;
};
LinenBands linenBands(glm::dvec3 p);

} // namespace scene
