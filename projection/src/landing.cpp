#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <projection/errors.h>
#include <projection/keystone.h>
#include <projection/landing.h>

namespace projection {

LandingPoint landingOf(const dmat4& K, const Viewing& v, const ProjectorModel& p, const dvec2& q) {
  LandingPoint l;
  l.q = q;
  l.target = v.windowPoint(q);
  const dvec4 clip = K * (v.clipFromView * (v.viewFromWorld * dvec4(l.target, 1.0)));
  const dvec2 ndc = dvec2(clip) / clip.w;
  l.drawnAt = p.ndcToPixel(ndc);
  l.shown = clip.w > 0.0 && std::abs(ndc.x) <= 1.0 && std::abs(ndc.y) <= 1.0;
  const Plane plane{v.C, v.n};
  const std::optional<dvec3> lit = clip.w > 0.0 ? p.litPoint(ndc, plane) : std::nullopt;
  const std::optional<dvec2> through = p.ndcThrough(l.target);
  if (through)
    l.shouldBe = p.ndcToPixel(*through);
  if (!lit || !through) { // drawn where the projector's light never reaches the plane
    l.shown = false;
    l.errorMm = l.errorPx = std::numeric_limits<double>::infinity();
    return l;
  }
  l.landed = *lit;
  l.errorMm = 1e3 * glm::length(l.landed - l.target);
  l.errorPx = glm::length(l.drawnAt - l.shouldBe);
  return l;
}

LandingReport measureLanding(const dmat4& K, const Viewing& v, const ProjectorModel& p, int columns,
                             int rows) {
  LandingReport r;
  double sumMm = 0.0, sumPx = 0.0;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      const dvec2 q(-1.0 + 2.0 * i / (columns - 1), -1.0 + 2.0 * j / (rows - 1));
      if (!p.ndcLighting(v.windowPoint(q))) {
        ++r.unlit;
        continue;
      }
      const LandingPoint l = landingOf(K, v, p, q);
      ++r.samples;
      if (!l.shown)
        ++r.lost;
      if (std::isfinite(l.errorMm)) {
        sumMm += l.errorMm;
        sumPx += l.errorPx;
      }
      r.maxMm = std::max(r.maxMm, l.errorMm);
      r.maxPx = std::max(r.maxPx, l.errorPx);
      // The worst point: a lost one before any shown one, then the largest error.
      auto badness = [](const LandingPoint& x) { return std::pair(!x.shown, x.errorMm); };
      if (r.samples == 1 || badness(l) > badness(r.worst))
        r.worst = l;
    }
  if (r.samples > 0) {
    r.meanMm = sumMm / static_cast<double>(r.samples);
    r.meanPx = sumPx / static_cast<double>(r.samples);
  }
  return r;
}

} // namespace projection
