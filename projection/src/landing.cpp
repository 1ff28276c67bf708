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

DepthSweep depthSweep(const dmat4& K, const Viewing& v, const ProjectorModel& p) {
  DepthSweep d;
  d.width = p.parameters().resolution.x;
  d.height = p.parameters().resolution.y;
  const size_t n = static_cast<size_t>(d.width) * d.height;
  for (auto* f : {&d.g, &d.effectiveNear, &d.effectiveFar, &d.rangeUsed, &d.bitsLost})
    f->assign(n, 0.0);
  auto set = [](std::vector<double>& f, DepthSweep::Range& r, size_t k, double x) {
    f[k] = x;
    if (std::isfinite(x)) {
      r.lo = std::min(r.lo, x);
      r.hi = std::max(r.hi, x);
    }
  };
  for (int j = 0; j < d.height; ++j)
    for (int i = 0; i < d.width; ++i) {
      const auto a = depthAt(K, v, p.pixelToNdc(dvec2(i + 0.5, j + 0.5)));
      if (!a) {
        ++d.nonPositive;
        continue;
      }
      const size_t k = static_cast<size_t>(j) * d.width + i;
      set(d.g, d.gRange, k, a->g);
      set(d.effectiveNear, d.nearRange, k, a->effectiveNear);
      set(d.effectiveFar, d.farRange, k, a->effectiveFar);
      set(d.rangeUsed, d.rangeRange, k, a->rangeUsed);
      set(d.bitsLost, d.bitsRange, k, -std::log2(a->rangeUsed));
      d.clipping += a->clipsKept;
      d.farUnbounded += !std::isfinite(a->effectiveFar);
    }
  d.orderingKept = row(K, 2).z > 0.0 && d.nonPositive == 0;
  return d;
}

double farUnboundedFraction(const dmat4& K, const Viewing& v, const ProjectorModel& p) {
  const int w = p.parameters().resolution.x, h = p.parameters().resolution.y;
  size_t unbounded = 0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const auto a = depthAt(K, v, p.pixelToNdc(dvec2(i + 0.5, j + 0.5)));
      unbounded += a && !std::isfinite(a->effectiveFar);
    }
  return double(unbounded) / (double(w) * double(h));
}

Parallax parallaxOnWindow(const Viewing& v, const dvec3& eyeA, const dvec3& eyeB,
                          std::span<const dvec3> points) {
  // Where the eye at `eye` sees x on the window plane.
  auto seen = [&](const dvec3& eye, const dvec3& x) {
    const double t = glm::dot(v.C - eye, v.n) / glm::dot(x - eye, v.n);
    return eye + (x - eye) * t;
  };
  Parallax r;
  double sum = 0.0;
  for (const dvec3& x : points) {
    const double e = 1e3 * glm::length(seen(eyeA, x) - seen(eyeB, x));
    r.maxMm = std::max(r.maxMm, e);
    sum += e;
  }
  r.meanMm = points.empty() ? 0.0 : sum / static_cast<double>(points.size());
  return r;
}

} // namespace projection
