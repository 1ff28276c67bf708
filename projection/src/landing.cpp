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
  // At projector NDC p, (q w', w') = G (p, 1) with G = M^-1; nothing is clipped as far where
  // the NDC z that K sends to +1, z1 = (g - kz.x q.x - kz.y q.y - kz.w) / kz.z with g = 1 / w',
  // is at or beyond that of an infinitely distant point, (f + n) / (f - n) (depthAt). With
  // w' > 0 and kz.z > 0 that is L(p) = 1 - (kz.x, kz.y, kz.w + kz.z (f + n) / (f - n)) . G (p, 1)
  // >= 0: a half-plane, so each row of pixel centres is counted as an interval, not pixel by
  // pixel (a projector of 8192 x 8192 in rtb explain).
  const dmat3 M(dvec3(K[0][0], K[0][1], K[0][3]), dvec3(K[1][0], K[1][1], K[1][3]),
                dvec3(K[3][0], K[3][1], K[3][3]));
  const dmat3 G = glm::inverse(M);
  const dvec4 kz = row(K, 2);
  if (!(kz.z > 0.0))
    return 0.0; // analyseKeystone refuses such a z row
  const double zInf = (v.far + v.near) / (v.far - v.near);
  const dvec3 wRow = row(G, 2);
  const dvec3 lRow = -(kz.x * row(G, 0) + kz.y * row(G, 1) + (kz.w + kz.z * zInf) * wRow);
  const int w = p.parameters().resolution.x, h = p.parameters().resolution.y;
  // Pixel centre i of a row at NDC x0 + i dx.
  const double x0 = p.pixelToNdc(dvec2(0.5, 0.5)).x, dx = p.pixelToNdc(dvec2(1.5, 0.5)).x - x0;
  size_t unbounded = 0;
  for (int j = 0; j < h; ++j) {
    const double y = p.pixelToNdc(dvec2(0.5, j + 0.5)).y;
    // a + b i >= 0 (L) and c + e i > 0 (w' > 0), i in [0, w).
    double lo = 0.0, hi = double(w) - 1.0;
    auto keep = [&](double a, double b, bool strict) {
      if (b == 0.0) {
        if (strict ? !(a > 0.0) : !(a >= 0.0))
          hi = -1.0;
        return;
      }
      const double t = -a / b;
      if (b > 0.0)
        lo = std::max(lo, strict ? std::floor(t) + 1.0 : std::ceil(t));
      else
        hi = std::min(hi, strict ? std::ceil(t) - 1.0 : std::floor(t));
    };
    keep(1.0 + lRow.x * x0 + lRow.y * y + lRow.z, lRow.x * dx, false);
    keep(wRow.x * x0 + wRow.y * y + wRow.z, wRow.x * dx, true);
    if (hi >= lo)
      unbounded += static_cast<size_t>(hi - lo + 1.0);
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
