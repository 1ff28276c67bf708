// Shared by the projection tests: random valid set-ups and small helpers.
#pragma once

#include <cmath>
#include <numbers>
#include <random>

#include <projection/keystone.h>
#include <projection/projector.h>
#include <projection/viewing.h>

namespace testing {

using namespace projection;

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline dvec3 randomUnit(std::mt19937_64& rng) {
  for (;;) {
    dvec3 v(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    const double l = glm::length(v);
    if (l > 0.1 && l <= 1.0)
      return v / l;
  }
}

// A unit vector perpendicular to n.
inline dvec3 randomPerpendicular(std::mt19937_64& rng, const dvec3& n) {
  for (;;) {
    dvec3 v = randomUnit(rng);
    v -= glm::dot(v, n) * n;
    if (glm::length(v) > 0.1)
      return glm::normalize(v);
  }
}

// A random window anywhere, in any orientation, and an eye in front of it.
inline ViewingInput randomViewing(std::mt19937_64& rng) {
  ViewingInput in;
  in.window.centre = dvec3(uniform(rng, -3, 3), uniform(rng, -3, 3), uniform(rng, 0, 3));
  in.window.normal = randomUnit(rng);
  in.window.up = randomPerpendicular(rng, in.window.normal);
  in.window.width = uniform(rng, 0.2, 3.0);
  in.window.height = uniform(rng, 0.2, 3.0);
  const dvec3 h = glm::cross(in.window.up, in.window.normal);
  in.eye = in.window.centre + uniform(rng, 0.3, 5.0) * in.window.normal + uniform(rng, -2, 2) * h +
           uniform(rng, -2, 2) * in.window.up;
  in.farDistance = uniform(rng, 1.0, 20.0);
  return in;
}

// A random projector on the viewer's side of the window that lights the whole window.
struct RandomSetup {
  Viewing viewing;
  Projector projector;
};

inline bool lightsWholeWindow(const Viewing& v, const ProjectorModel& pm) {
  for (dvec2 q : {dvec2(-1, -1), dvec2(1, -1), dvec2(1, 1), dvec2(-1, 1)}) {
    auto p = pm.ndcThrough(v.windowPoint(q));
    if (!p || std::abs(p->x) >= 1.0 || std::abs(p->y) >= 1.0)
      return false;
  }
  return true;
}

inline RandomSetup randomSetup(std::mt19937_64& rng) {
  for (;;) {
    RandomSetup s;
    s.viewing = computeViewing(randomViewing(rng));
    const Viewing& v = s.viewing;
    Projector& p = s.projector;
    const double size = std::max(v.width, v.height);
    p.position = v.C + uniform(rng, 0.5, 3.0) * size * v.n + uniform(rng, -2, 2) * size * v.h +
                 uniform(rng, -2, 2) * size * v.u;
    p.lookAt = v.windowPoint(dvec2(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3)));
    p.upHint = randomUnit(rng);
    p.throwRatio = uniform(rng, 0.5, 2.5);
    p.lensShift = dvec2(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3));
    p.resolution = glm::ivec2(std::uniform_int_distribution<int>(320, 4096)(rng),
                              std::uniform_int_distribution<int>(240, 2160)(rng));
    try {
      ProjectorModel pm(p);
      if (!lightsWholeWindow(v, pm))
        continue;
      windowNdcFromProjectorNdc(v, pm); // throws where w' would change sign
      return s;
    } catch (const std::exception&) {
      continue;
    }
  }
}

// A window on the table, a projector at its foot tilted by `tiltDeg` from the normal, its
// optical axis through the window centre: the paper's own geometry (pure vertical tilt).
struct PaperGeometry {
  Viewing viewing;
  Projector projector;
};

inline PaperGeometry paperGeometry(double tiltDeg, double D, double throwRatio) {
  ViewingInput in;
  in.window = Window{dvec3(0, 0, 0.8), dvec3(0, 0, 1), dvec3(0, 1, 0), 0.6, 1.6};
  in.eye = dvec3(0.3, -1.5, 3.0);
  in.farDistance = 10.0;
  PaperGeometry g{computeViewing(in), {}};
  const double a = tiltDeg * std::numbers::pi / 180.0;
  g.projector.position = in.window.centre + D * dvec3(0.0, -std::sin(a), std::cos(a));
  g.projector.lookAt = in.window.centre;
  g.projector.upHint = dvec3(0, 1, 0); // image up runs along the table, away from the projector
  g.projector.throwRatio = throwRatio;
  g.projector.resolution = glm::ivec2(1024, 768);
  return g;
}

inline double maxAbsDiff(const dmat4& a, const dmat4& b) {
  double m = 0.0;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      m = std::max(m, std::abs(a[c][r] - b[c][r]));
  return m;
}

} // namespace testing
