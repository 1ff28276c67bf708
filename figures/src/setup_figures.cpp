#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string_view>

#include <figures/setup_figures.h>
#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>

#include <projection/errors.h>
#include <projection/keystone.h>
#include <projection/landing.h>

namespace figures {

const Mark& SetupFigure::mark(std::string_view label) const {
  for (const Mark& m : marks)
    if (m.label == label)
      return m;
  throw std::out_of_range(fmt::format("figure {} has no mark {}", name, label));
}

namespace {

using glm::dvec2;
using projection::dmat4;
using projection::dvec3;
using projection::dvec4;
using projection::SiteProjection;
using projection::Viewing;

constexpr Rgb kInk{0.12, 0.12, 0.12};
constexpr Rgb kGrey{0.55, 0.55, 0.55};
constexpr Rgb kFaint{0.93, 0.93, 0.93};
constexpr Rgb kWindow{0.84, 0.89, 0.97};    // the window's fill
constexpr Rgb kFrustum{0.15, 0.33, 0.75};   // the eye's frustum
constexpr Rgb kProjector{0.85, 0.42, 0.02}; // the projector, its axis and its light
constexpr Rgb kFootprint{1.0, 0.93, 0.70};  // what the projector lights
constexpr Rgb kLanded{0.80, 0.08, 0.10};    // where the pre-warped window lands
constexpr Rgb kEye{0.05, 0.50, 0.20};       // VP
constexpr double kLabel = 3.4;              // label size, mm
constexpr double kSmall = 2.7;              // value and tick size, mm
constexpr double kPi = std::numbers::pi;

// The smallest rectangle holding some points.
struct Box {
  dvec2 lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
  void add(dvec2 p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
};

// A box of the drawing's own units fitted into a rectangle of the page, centred, the same
// scale both ways.
struct Fit {
  double scale = 1.0;
  dvec2 from{0.0}, to{0.0};
  Fit(const Box& box, dvec2 pageLo, dvec2 pageHi) {
    const dvec2 size = glm::max(box.hi - box.lo, dvec2(1e-9));
    scale = std::min((pageHi.x - pageLo.x) / size.x, (pageHi.y - pageLo.y) / size.y);
    from = 0.5 * (box.lo + box.hi);
    to = 0.5 * (pageLo + pageHi);
  }
  dvec2 operator()(dvec2 p) const { return to + scale * (p - from); }
};

std::vector<dvec2> rectangle(dvec2 lo, dvec2 hi) {
  return {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
}

// A label beside a point, pushed `away` (a page direction) from it.
void label(Canvas& c, const std::string& text, dvec2 at, dvec2 away, Rgb colour = kInk,
           double size = kLabel) {
  const double len = glm::length(away);
  const dvec2 d = len > 0 ? away / len : dvec2(1, 0);
  const dvec2 p = at + d * (1.2 + 0.35 * size) - dvec2(0, 0.35 * size);
  // Kept on the page: its left end moved in where it would stick out.
  const double w = c.textWidth(text, size);
  const double left =
      std::clamp(p.x - (0.5 - 0.5 * d.x) * w, 1.0, std::max(1.0, c.size().x - 1.0 - w));
  c.text(text, {left, std::clamp(p.y, size, c.size().y - 1.0)}, size, colour, 0);
}

void title(Canvas& c, const SetupFigure& f) {
  c.text(f.title, {8, f.sizeMm.y - 9}, 4.2, kInk, 0, true);
}

// The values along the bottom of the page, in columns of three lines.
void valuesBlock(Canvas& c, const std::vector<std::string>& values, dvec2 at, double column) {
  for (size_t i = 0; i < values.size(); ++i)
    c.text(values[i],
           at + dvec2(column * static_cast<double>(i / 3), -4.0 * static_cast<double>(i % 3)),
           kSmall, kInk);
}

std::string metres(double x) {
  return fmt::format("{:.3f} m", x);
}
std::string degrees(double rad) {
  return fmt::format("{:.2f}\u00b0", rad * 180.0 / kPi);
}

// Where the optical axis meets the window plane, from the projector's pose alone.
std::optional<dvec3> axisHit(const Viewing& v, const projection::ProjectorModel& p) {
  const dvec3& o = p.axis();
  const double along = glm::dot(o, v.n);
  if (std::abs(along) < 1e-12)
    return std::nullopt;
  const double t = glm::dot(v.C - p.parameters().position, v.n) / along;
  if (t <= 0)
    return std::nullopt;
  return p.parameters().position + t * o;
}

// The projector's image corners lit on the window plane, (-1,-1), (1,-1), (1,1), (-1,1);
// empty when one does not reach it.
std::optional<std::array<dvec3, 4>> footprint(const Viewing& v,
                                              const projection::ProjectorModel& p) {
  std::array<dvec3, 4> out;
  const std::vector<dvec2> corners = rectangle(dvec2(-1), dvec2(1));
  for (size_t i = 0; i < 4; ++i) {
    const auto lit = p.litPoint(corners[i], projection::Plane{v.C, v.n});
    if (!lit)
      return std::nullopt;
    out[i] = *lit;
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// 1. The set-up in 3D.

SetupFigure overview(const SiteProjection& sp) {
  const Viewing v = sp.viewing;
  SetupFigure f;
  f.name = "setup";
  f.title = fmt::format("1  The set-up of {}", sp.site.file);
  f.sizeMm = {200, 160};

  const dvec3 C4 = v.C2 + v.C3 - v.C1;
  const std::array<dvec3, 4> window = {v.C1, v.C2, C4, v.C3};
  // The frustum's edges: from VP through the corners, on to the far plane or, when that is
  // far beyond the table, to 1.3 d (the rest dashed off the figure).
  const double reach = std::min(v.far, 1.3 * v.d);
  const bool farShown = v.far <= reach;
  auto atDepth = [v](const dvec3& corner, double depth) {
    return v.VP + (corner - v.VP) * (depth / v.d);
  };

  std::vector<dvec3> points(window.begin(), window.end());
  points.insert(points.end(), {v.VP, v.P});
  for (const dvec3& k : window)
    points.push_back(atDepth(k, reach));
  std::optional<dvec3> hit;
  std::optional<std::array<dvec3, 4>> lit;
  if (sp.projector) {
    points.push_back(sp.projector->parameters().position);
    hit = axisHit(v, *sp.projector);
    lit = footprint(v, *sp.projector);
    if (hit)
      points.push_back(*hit);
    if (lit)
      points.insert(points.end(), lit->begin(), lit->end());
  }
  // The window plane drawn as far as the things on it reach (P, the footprint).
  Box plane;
  for (const dvec3& p : points)
    if (std::abs(glm::dot(p - v.C, v.n)) < 1e-9 * (1 + v.d))
      plane.add(v.windowNdc(p));
  plane.lo -= dvec2(0.15);
  plane.hi += dvec2(0.15);
  const std::vector<dvec3> planeCorners = {
      v.windowPoint(plane.lo), v.windowPoint({plane.hi.x, plane.lo.y}), v.windowPoint(plane.hi),
      v.windowPoint({plane.lo.x, plane.hi.y})};

  // The overview camera: looking at the middle of everything from beside and above the
  // window (against h, a little against u, along n), through a frustum of its own.
  dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const dvec3& p : points) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const dvec3 centre = 0.5 * (lo + hi);
  double radius = 0;
  for (const dvec3& p : points)
    radius = std::max(radius, glm::length(p - centre));
  const dvec3 toCamera = glm::normalize(-1.0 * v.h - 0.35 * v.u + 0.6 * v.n);
  const dvec3 worldUp(0, 0, 1);
  const dvec3 cameraUp = std::abs(glm::dot(toCamera, worldUp)) < 0.95 ? worldUp : v.u;
  const double halfAngle = 22.0 * kPi / 180.0;
  const dvec3 camera = centre + toCamera * (1.1 * radius / std::sin(halfAngle));
  const dmat4 cameraFromWorld = glm::lookAt(camera, centre, cameraUp);
  const double nearC = 0.05 * radius, side = nearC * std::tan(halfAngle);
  const dmat4 clip =
      projection::frustumMatrix(-side, side, -side, side, nearC, 100.0 * radius) * cameraFromWorld;
  auto ndc = [clip](const dvec3& p) { return dvec2(projection::transformPoint(clip, p)); };

  Box box;
  for (const dvec3& p : points)
    box.add(ndc(p));
  for (const dvec3& p : planeCorners)
    box.add(ndc(p));
  const Fit fit(box, {12, 28}, {f.sizeMm.x - 12, f.sizeMm.y - 16});
  auto at = [fit, ndc](const dvec3& p) { return fit(ndc(p)); };

  const dvec2 pageC = at(v.C);
  const double arrowLength = 0.3 * std::max(v.width, v.height);
  f.marks = {{"C", pageC},
             {"n", at(v.C + arrowLength * v.n)},
             {"u", at(v.C + arrowLength * v.u)},
             {"h", at(v.C + arrowLength * v.h)},
             {"C1", at(v.C1)},
             {"C2", at(v.C2)},
             {"C3", at(v.C3)},
             {"C4", at(C4)}, // the upper right corner, unlabelled (the paper names three)
             {"VP", at(v.VP)},
             {"P", at(v.P)}};
  if (sp.projector)
    f.marks.push_back({"PS", at(sp.projector->parameters().position)});
  if (hit)
    f.marks.push_back({"H", at(*hit)});

  f.values = {fmt::format("d = (VP - C) . n = {}", metres(v.d)),
              fmt::format("near = {}{}", metres(v.near), v.explicitNear ? "" : " (= d)"),
              fmt::format("far = d + f = {}", metres(v.far)),
              fmt::format("width = {}, height = {}", metres(v.width), metres(v.height)),
              fmt::format("P = VP - d n = ({:.3f}, {:.3f}, {:.3f})", v.P.x, v.P.y, v.P.z),
              fmt::format("VP = ({:.3f}, {:.3f}, {:.3f})", v.VP.x, v.VP.y, v.VP.z)};
  if (sp.projector) {
    const dvec3 ps = sp.projector->parameters().position;
    f.values.push_back(fmt::format("PS = ({:.3f}, {:.3f}, {:.3f})", ps.x, ps.y, ps.z));
  }

  f.draw = [=](Canvas& c) {
    title(c, f);
    auto onPage = [&at](const auto& world) {
      std::vector<dvec2> out;
      for (const dvec3& p : world)
        out.push_back(at(p));
      return out;
    };
    c.polygon(onPage(planeCorners), kFaint, kGrey, 0.2);
    const std::vector<dvec2> foot = lit ? onPage(*lit) : std::vector<dvec2>{};
    if (lit)
      c.polygon(foot, kFootprint, kFootprint, 0.1);
    const std::vector<dvec2> win = onPage(window);
    c.polygon(win, kWindow, kInk, 0.45);
    if (lit) {
      c.polyline(foot, kProjector, 0.35, true);
      const dvec2 ps = at(sp.projector->parameters().position);
      for (const dvec2& q : foot)
        c.polyline({ps, q}, kProjector, 0.2);
      label(c, "footprint", foot[3], foot[3] - foot[1], kProjector, kSmall);
    }
    if (sp.projector) {
      const dvec2 ps = at(sp.projector->parameters().position);
      if (hit) {
        const dvec2 h = at(*hit);
        c.polyline({ps, h}, kProjector, 0.45, false, 1.2);
        label(c, "o", 0.5 * (ps + h), dvec2(-(h - ps).y, (h - ps).x), kProjector);
        c.disc(h, 0.8, kProjector);
        const dvec2 across(-(h - ps).y, (h - ps).x);
        label(c, "H", h, across.y > 0 ? across : -across, kProjector);
      }
      c.disc(ps, 1.3, kProjector);
      label(c, "PS", ps, dvec2(-1, 1), kProjector);
    }
    // The frustum.
    const dvec2 vp = at(v.VP);
    for (const dvec3& k : window) {
      c.polyline({vp, at(k)}, kFrustum, 0.3);
      c.polyline({at(k), at(atDepth(k, reach))}, kFrustum, 0.3, false, farShown ? 0 : 1.0);
    }
    std::vector<dvec2> far;
    for (const dvec3& k : window)
      far.push_back(at(atDepth(k, reach)));
    if (farShown) {
      c.polyline(far, kFrustum, 0.35, true);
      label(c, "far", far[1], far[1] - far[3], kFrustum);
    } else {
      label(c, fmt::format("to far = d + f = {:.2f} m", v.far), far[0], far[0] - far[2], kFrustum,
            kSmall);
    }
    if (v.explicitNear) {
      std::vector<dvec2> nearRect;
      for (const dvec3& k : window)
        nearRect.push_back(at(atDepth(k, v.near)));
      c.polyline(nearRect, kFrustum, 0.35, true);
      label(c, "near", nearRect[0], nearRect[0] - nearRect[2], kFrustum);
    } else {
      label(c, "near = d: the window", 0.5 * (win[0] + win[1]), 0.5 * (win[0] + win[1]) - pageC,
            kFrustum, kSmall);
    }
    // The eye, its foot on the window plane, d.
    const dvec2 p = at(v.P);
    c.polyline({vp, p}, kEye, 0.3, false, 0.8);
    label(c, "d", 0.5 * (vp + p), dvec2(-(p - vp).y, (p - vp).x), kEye);
    c.disc(p, 0.8, kEye);
    label(c, "P", p, p - pageC, kEye);
    c.disc(vp, 1.3, kEye);
    label(c, "VP", vp, dvec2(1, 1), kEye);
    // The window's frame.
    for (const char* name : {"C1", "C2", "C3"}) {
      const dvec2 q = f.mark(name).at;
      c.disc(q, 0.7, kInk);
      label(c, name, q, q - pageC);
    }
    c.disc(pageC, 0.7, kInk);
    label(c, "C", pageC, dvec2(-1, -1));
    for (const char* name : {"n", "u", "h"}) {
      const dvec2 tip = f.mark(name).at;
      c.arrow(pageC, tip, kInk, 0.4, 2.2);
      label(c, name, tip, tip - pageC);
    }
    valuesBlock(c, f.values, {10, 20}, 64);
  };
  return f;
}

// ---------------------------------------------------------------------------------------
// 2. The tilted projector, seen along h.

// The angle of a page direction, degrees counter-clockwise from up (Canvas::arcArrow).
double pageAngle(dvec2 d) {
  return std::atan2(-d.x, d.y) * 180.0 / kPi;
}

std::optional<SetupFigure> sideView(const SiteProjection& sp) {
  const Viewing v = sp.viewing;
  const projection::ProjectorModel pm = *sp.projector;
  const std::optional<dvec3> hit = axisHit(v, pm);
  if (!hit)
    return std::nullopt;
  SetupFigure f;
  f.name = "side";
  f.title = "2  The tilted projector, seen along h (eq. 13)";
  f.sizeMm = {200, 150};

  const dvec3 ps = pm.parameters().position, o = pm.axis();
  const double D = glm::length(*hit - ps);
  const double sinAlpha = glm::dot(v.u, o);
  const double alpha = std::asin(std::clamp(sinAlpha, -1.0, 1.0));
  const double cosAlpha = std::cos(alpha);
  // A window point y along u from H: to the window's far edge along u, or its near one
  // when H lies on the far edge.
  const double hS = glm::dot(*hit - v.C, v.u);
  double y = 0.5 * v.height - hS;
  if (std::abs(y) < 0.1 * v.height)
    y = -0.5 * v.height - hS;
  const dvec3 Y = *hit + y * v.u;
  const dvec3 F = *hit + (y * sinAlpha) * o; // the foot of Y on the optical axis

  auto plane2 = [v](const dvec3& p) {
    return dvec2(glm::dot(p - v.C, v.u), glm::dot(p - v.C, v.n));
  };
  std::vector<dvec3> rays;
  for (double t : {-1.0, 1.0})
    if (const auto l = pm.litPoint({0, t}, projection::Plane{v.C, v.n}))
      rays.push_back(*l);
  Box box;
  for (const dvec3& p : {ps, *hit, Y, F, v.C - 0.5 * v.height * v.u, v.C + 0.5 * v.height * v.u})
    box.add(plane2(p));
  for (const dvec3& p : rays)
    box.add(plane2(p));
  box.add({plane2(ps).x, 0});
  box.lo -= dvec2(0.1 * (box.hi.x - box.lo.x), 0.12 * (box.hi.y - box.lo.y));
  box.hi += dvec2(0.1 * (box.hi.x - box.lo.x), 0.05 * (box.hi.y - box.lo.y));
  const Fit fit(box, {14, 32}, {f.sizeMm.x - 14, f.sizeMm.y - 16});
  auto at = [fit, plane2](const dvec3& p) { return fit(plane2(p)); };

  f.marks = {{"PS", at(ps)}, {"H", at(*hit)}, {"Y", at(Y)}, {"F", at(F)}};
  const double imageY = D * y * cosAlpha / (D + y * sinAlpha);
  f.values = {fmt::format("D = |PS - H| = {}", metres(D)),
              fmt::format("alpha = asin(u . o) = {}", degrees(alpha)),
              fmt::format("y = {}", metres(y)),
              fmt::format("y sin(alpha) = {}", metres(y * sinAlpha)),
              fmt::format("y cos(alpha) = {}", metres(y * cosAlpha)),
              fmt::format("D y cos(alpha) / (D + y sin(alpha)) = {} (eq. 13)", metres(imageY))};
  const double across = glm::dot(v.h, o);
  const double roll = sp.keystone.paper ? sp.keystone.paper->roll : 0.0;
  if (std::abs(across) > 1e-9)
    f.values.push_back(
        fmt::format("h . o = {:.4f}: not in this view (the paper assumes 0)", across));
  if (std::abs(roll) > 1e-9)
    f.values.push_back(fmt::format("roll = {} (the paper assumes 0)", degrees(roll)));

  f.draw = [=](Canvas& c) {
    title(c, f);
    const dvec2 lo = fit(box.lo), hi = fit(box.hi);
    c.polyline({{lo.x, fit({0, 0}).y}, {hi.x, fit({0, 0}).y}}, kGrey, 0.3);
    const dvec2 w0 = at(v.C - 0.5 * v.height * v.u), w1 = at(v.C + 0.5 * v.height * v.u);
    c.polyline({w0, w1}, kFrustum, 1.2);
    label(c, "window (along u)", w0, dvec2(0, -1), kFrustum, kSmall);
    c.arrow(w1 + dvec2(2, -3), w1 + dvec2(10, -3), kInk, 0.3, 1.8);
    c.text("u", w1 + dvec2(11, -4), kLabel);
    const dvec2 pPS = at(ps), pH = at(*hit), pY = at(Y), pF = at(F);
    for (const dvec3& r : rays)
      c.polyline({pPS, at(r)}, kProjector, 0.25, false, 1.0);
    // The normal through PS and alpha from it to the axis.
    const dvec2 foot = fit({plane2(ps).x, 0});
    c.polyline({pPS, foot}, kGrey, 0.3, false, 0.8);
    label(c, "-n", 0.5 * (pPS + foot), dvec2(-1, 0), kGrey, kSmall);
    const double r = 0.22 * glm::length(pH - pPS);
    // The arc from -n to the axis, the short way round (none for an untilted projector).
    const double from = pageAngle(foot - pPS);
    const double to = from + std::remainder(pageAngle(pH - pPS) - from, 360.0);
    if (std::abs(to - from) > 0.5) {
      c.arcArrow(pPS, r, from, to, kProjector, 0.35);
      const double mid = 0.5 * (from + to) * kPi / 180.0;
      c.text("\u03b1", pPS + (r + 2.5) * dvec2(-std::sin(mid), std::cos(mid)) - dvec2(1, 1), kLabel,
             kProjector);
    }
    // The optical axis, D, and on beyond H to F.
    c.polyline({pPS, pH}, kProjector, 0.5);
    const dvec2 side = glm::normalize(dvec2(-(pH - pPS).y, (pH - pPS).x));
    label(c, "D", 0.5 * (pPS + pH), side.y > 0 ? side : -side, kProjector);
    c.polyline({pH, pF}, kProjector, 0.4, false, 1.0);
    c.polyline({pPS, pY}, kGrey, 0.25);
    // The triangle H, F, Y.
    c.polyline({pH, pY}, kInk, 0.5);
    c.polyline({pF, pY}, kInk, 0.35);
    // Along the axis towards the projector, and across it towards Y (both from the pose, so
    // that a projector with no tilt, F = H, still has them).
    const dvec2 along = glm::normalize(pPS - pH), acrossAxis = glm::normalize(pY - pF);
    c.polyline({pF + 2.0 * along, pF + 2.0 * (along + acrossAxis), pF + 2.0 * acrossAxis}, kInk,
               0.25);
    // F apart from H only where the projector tilts (y sin(alpha) drawn at least 1 mm).
    const bool tilted = glm::length(pF - pH) >= 1.0;
    label(c, "y", 0.5 * (pH + pY), dvec2(0, -1));
    if (tilted)
      label(c, "y sin \u03b1", 0.5 * (pH + pF), -acrossAxis, kInk, kSmall);
    label(c, "y cos \u03b1", 0.5 * (pF + pY), -along, kInk, kSmall);
    for (const auto& [name, p] : {std::pair{"H", pH}, std::pair{"Y", pY}, std::pair{"F", pF}}) {
      if (std::string_view(name) == "F" && !tilted)
        continue;
      c.disc(p, 0.7, kInk);
      label(c, name, p,
            p == pH   ? dvec2(-1, -1)
            : p == pY ? dvec2(1, -1)
                      : acrossAxis * -1.0 + along);
    }
    c.disc(pPS, 1.3, kProjector);
    label(c, "PS", pPS, dvec2(-1, 1), kProjector);
    // A scale bar.
    const double bar = std::pow(10.0, std::floor(std::log10(0.4 * (box.hi.x - box.lo.x))));
    const dvec2 b0{14, 38};
    c.polyline({b0, b0 + dvec2(bar * fit.scale, 0)}, kInk, 0.6);
    c.text(fmt::format("{:g} m", bar), b0 + dvec2(0.5 * bar * fit.scale, 1.5), kSmall, kInk, 0.5);
    valuesBlock(c, f.values, {10, 24}, 64);
  };
  return f;
}

// ---------------------------------------------------------------------------------------
// 3. The pre-warped image beside its footprint.

std::vector<double> steps(int n) {
  std::vector<double> out;
  for (int i = 0; i <= n; ++i)
    out.push_back(-1.0 + 2.0 * i / n);
  return out;
}

// The boundary of [-1, 1]^2, counter-clockwise from (-1, -1), n points a side.
std::vector<dvec2> squareBoundary(int n) {
  const std::vector<dvec2> corners = rectangle(dvec2(-1), dvec2(1));
  std::vector<dvec2> out;
  for (size_t k = 0; k < 4; ++k)
    for (int i = 0; i < n; ++i)
      out.push_back(corners[k] +
                    (corners[(k + 1) % 4] - corners[k]) * (i / static_cast<double>(n)));
  return out;
}

SetupFigure prewarp(const SiteProjection& sp) {
  const Viewing v = sp.viewing;
  const projection::ProjectorModel pm = *sp.projector;
  SetupFigure f;
  f.name = "prewarp";
  f.title = fmt::format("3  The pre-warped image (keystone = {}) and what the projector lights",
                        projection::toString(sp.keystone.mode));
  f.sizeMm = {240, 130};

  // Left: projector NDC in a rectangle of the image's aspect.
  const double aspect = pm.aspect();
  const dvec2 leftLo{10, 36}, leftHi{112, f.sizeMm.y - 18};
  const double halfW = std::min(0.5 * (leftHi.x - leftLo.x), 0.5 * (leftHi.y - leftLo.y) / aspect);
  const dvec2 leftCentre = 0.5 * (leftLo + leftHi);
  auto image = [=](dvec2 ndc) { return leftCentre + dvec2(ndc.x * halfW, ndc.y * halfW * aspect); };
  // The pre-warp: a window point through clipFromWorld (K F T), divided; none where w' <= 0.
  auto warped = [K = sp.clipFromWorld, v](dvec2 q) -> std::optional<dvec2> {
    const dvec4 clip = K * dvec4(v.windowPoint(q), 1.0);
    if (!(clip.w > 0))
      return std::nullopt;
    return dvec2(clip.x, clip.y) / clip.w;
  };
  // Right: the window plane in metres along h and u.
  const projection::Plane plane{v.C, v.n};
  auto onPlane = [v](const dvec3& p) {
    return dvec2(glm::dot(p - v.C, v.h), glm::dot(p - v.C, v.u));
  };
  auto lit = [pm, plane](dvec2 ndc) { return pm.litPoint(ndc, plane); };
  Box right;
  right.add({-0.5 * v.width, -0.5 * v.height});
  right.add({0.5 * v.width, 0.5 * v.height});
  for (double t : steps(16))
    for (const dvec2 ndc : {dvec2(t, -1), dvec2(t, 1), dvec2(-1, t), dvec2(1, t)})
      if (const auto l = lit(ndc))
        right.add(onPlane(*l));
  right.lo = glm::max(right.lo, dvec2(-3.0 * v.width, -3.0 * v.height));
  right.hi = glm::min(right.hi, dvec2(3.0 * v.width, 3.0 * v.height));
  const Fit fit(right, {128, 36}, {f.sizeMm.x - 10, f.sizeMm.y - 18});
  auto table = [=](dvec2 m) { return fit(m); };

  const std::pair<const char*, dvec2> corners[] = {
      {"C1", {-1, -1}}, {"C2", {1, -1}}, {"C3", {-1, 1}}};
  for (const auto& [name, q] : corners) {
    if (const auto w = warped(q))
      f.marks.push_back({std::string(name) + "'", image(*w)});
    f.marks.push_back({name, table(onPlane(v.windowPoint(q)))});
  }
  f.marks.push_back({"image(-1,-1)", image({-1, -1})});
  f.marks.push_back({"image(1,1)", image({1, 1})});
  const std::pair<const char*, dvec2> litCorners[] = {{"lit(-1,-1)", {-1, -1}},
                                                      {"lit(1,-1)", {1, -1}},
                                                      {"lit(1,1)", {1, 1}},
                                                      {"lit(-1,1)", {-1, 1}}};
  for (const auto& [name, ndc] : litCorners)
    if (const auto l = lit(ndc))
      f.marks.push_back({name, table(onPlane(*l))});

  const projection::LandingReport landing =
      projection::measureLanding(sp.keystone.matrix, v, pm, 33, 25);
  const glm::ivec2 res = pm.parameters().resolution;
  f.values = {fmt::format("projector image {} x {} px", res.x, res.y),
              fmt::format("keystone = {}", projection::toString(sp.keystone.mode)),
              fmt::format("window lit = {:.1f} %", 100.0 * projection::litFraction(v, pm)),
              fmt::format("landing error, max = {:.3f} mm", landing.maxMm),
              fmt::format("landing error, max px = {:.3f} projector px", landing.maxPx)};

  const std::vector<dvec2> square = squareBoundary(32);
  f.draw = [=](Canvas& c) {
    title(c, f);
    // Left: the frame the projector is given.
    const std::vector<dvec2> frame = rectangle(image({-1, -1}), image({1, 1}));
    c.polygon(frame, {1, 1, 1}, kInk, 0.4);
    c.clip(frame);
    std::vector<dvec2> outline;
    for (const dvec2 q : square)
      if (const auto w = warped(q))
        outline.push_back(image(*w));
    c.polygon(outline, kWindow, kInk, 0.45);
    auto warpedLine = [&](dvec2 a, dvec2 b, Rgb colour, double width) {
      std::vector<dvec2> pts;
      for (int i = 0; i <= 16; ++i)
        if (const auto w = warped(a + (b - a) * (i / 16.0)))
          pts.push_back(image(*w));
      c.polyline(pts, colour, width);
    };
    for (double s : steps(6))
      warpedLine({s, -1}, {s, 1}, kFrustum, 0.15);
    for (double t : steps(8))
      warpedLine({-1, t}, {1, t}, kFrustum, 0.15);
    if (const auto c0 = warped({0, 0}), cu = warped({0, 0.5}), ch = warped({0.5, 0});
        c0 && cu && ch) {
      c.arrow(image(*c0), image(*cu), kInk, 0.4, 2.0);
      c.text("u", image(*cu) + dvec2(1, 1), kLabel);
      c.arrow(image(*c0), image(*ch), kInk, 0.4, 2.0);
      c.text("h", image(*ch) + dvec2(1, 1), kLabel);
    }
    c.unclip();
    for (const auto& [name, q] : corners)
      if (const auto w = warped(q)) {
        c.disc(image(*w), 0.7, kInk);
        label(c, std::string(name) + "'", image(*w), *w - warped({0, 0}).value_or(dvec2(0.0)));
      }
    c.text(fmt::format("the frame drawn: {} x {} projector pixels", res.x, res.y),
           {leftCentre.x, image({0, -1}).y - 5}, kSmall, kInk, 0.5);

    // Right: the window plane, what the projector lights, and where the frame lands.
    std::vector<dvec2> foot;
    for (const dvec2 q : square)
      if (const auto l = lit(q))
        foot.push_back(table(onPlane(*l)));
    const std::vector<dvec2> panel = rectangle(table(right.lo), table(right.hi));
    c.clip(panel);
    c.polygon(foot, kFootprint, kProjector, 0.35);
    for (double s : steps(8)) {
      std::vector<dvec2> col, rowPts;
      for (double t : steps(16)) {
        if (const auto l = lit({s, t}))
          col.push_back(table(onPlane(*l)));
        if (const auto l = lit({t, s}))
          rowPts.push_back(table(onPlane(*l)));
      }
      c.polyline(col, kProjector, 0.12);
      c.polyline(rowPts, kProjector, 0.12);
    }
    const std::vector<dvec2> win =
        rectangle(table({-0.5 * v.width, -0.5 * v.height}), table({0.5 * v.width, 0.5 * v.height}));
    c.polyline(win, kInk, 0.5, true);
    for (double s : steps(6))
      c.polyline(
          {table({0.5 * s * v.width, -0.5 * v.height}), table({0.5 * s * v.width, 0.5 * v.height})},
          kFrustum, 0.15);
    for (double t : steps(8))
      c.polyline(
          {table({-0.5 * v.width, 0.5 * t * v.height}), table({0.5 * v.width, 0.5 * t * v.height})},
          kFrustum, 0.15);
    // The pre-warped window's outline, lit by the projector: where the frame lands.
    std::vector<dvec2> landed;
    for (const dvec2 q : square)
      if (const auto w = warped(q))
        if (const auto l = lit(*w))
          landed.push_back(table(onPlane(*l)));
    c.polyline(landed, kLanded, 0.35, true, 1.2);
    c.unclip();
    c.polyline(panel, kGrey, 0.2, true);
    for (const auto& [name, q] : corners) {
      const dvec2 p = table(onPlane(v.windowPoint(q)));
      c.disc(p, 0.7, kInk);
      label(c, name, p, p - table({0, 0}));
    }
    c.text("the window plane (along h and u): window, footprint,", {panel[0].x, panel[0].y - 5},
           kSmall, kInk);
    c.text("and where the drawn frame lands (red, dashed)", {panel[0].x, panel[0].y - 8.5}, kSmall,
           kLanded);
    valuesBlock(c, f.values, {10, 22}, 60);
  };
  return f;
}

// ---------------------------------------------------------------------------------------
// 4. Depth along a row.

Rgb zRowColour(projection::ZRow z) {
  switch (z) {
  case projection::ZRow::Paper:
    return kInk;
  case projection::ZRow::Normalised:
    return kFrustum;
  case projection::ZRow::NearExact:
    return kLanded;
  }
  return kInk;
}

// About five round steps between lo and hi.
std::vector<double> ticks(double lo, double hi) {
  const double raw = (hi - lo) / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / p < 1.5 ? p : raw / p < 3.5 ? 2 * p : raw / p < 7.5 ? 5 * p : 10 * p;
  std::vector<double> out;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step)
    out.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return out;
}

struct Axes {
  dvec2 lo, hi;          // page
  double x0, x1, y0, y1; // data
  dvec2 operator()(double x, double y) const {
    return {lo.x + (x - x0) / (x1 - x0) * (hi.x - lo.x),
            lo.y + (y - y0) / (y1 - y0) * (hi.y - lo.y)};
  }
  void draw(Canvas& c, const std::string& yLabel, const std::string& xLabel) const {
    c.polyline(rectangle(lo, hi), kInk, 0.3, true);
    for (double t : ticks(x0, x1)) {
      const dvec2 p = (*this)(t, y0);
      c.polyline({p, p + dvec2(0, 1.2)}, kInk, 0.25);
      c.text(fmt::format("{:g}", t), p - dvec2(0, 3.5), kSmall, kInk, 0.5);
    }
    for (double t : ticks(y0, y1)) {
      const dvec2 p = (*this)(x0, t);
      c.polyline({p, p + dvec2(1.2, 0)}, kInk, 0.25);
      c.text(fmt::format("{:g}", t), p - dvec2(1.2, 0.9), kSmall, kInk, 1.0);
    }
    c.text(yLabel, {lo.x, hi.y + 2}, kSmall, kInk);
    if (!xLabel.empty())
      c.text(xLabel, {hi.x, lo.y - 7}, kSmall, kInk, 1.0);
  }
  // A series, broken where a value is not finite.
  void series(Canvas& c, const std::vector<double>& xs, const std::vector<double>& ys, Rgb colour,
              double dash) const {
    std::vector<dvec2> run;
    auto flush = [&] {
      if (run.size() > 1)
        c.polyline(run, colour, 0.45, false, dash);
      run.clear();
    };
    for (size_t i = 0; i < xs.size(); ++i) {
      if (std::isfinite(ys[i]))
        run.push_back((*this)(xs[i], ys[i]));
      else
        flush();
    }
    flush();
  }
};

// One line of pixels (a row or a column) in two panels: where near and far land in NDC z,
// and the distances clipped as near and far, with bars above where far is unbounded.
struct DepthPanels {
  std::string heading;
  std::vector<DepthRow> lines;
  double pixels = 0; // along the line
  Axes ndc, distance;
};

void drawDepthPanels(Canvas& c, const DepthPanels& d, const Viewing& v, const std::string& xLabel) {
  c.text(d.heading, {d.ndc.lo.x, d.ndc.hi.y + 8}, kLabel, kInk, 0, true);
  c.polygon(rectangle(d.ndc(0, std::max(-1.0, d.ndc.y0)), d.ndc(d.pixels, std::min(1.0, d.ndc.y1))),
            kFaint, kFaint, 0.1);
  c.clip(rectangle(d.ndc.lo, d.ndc.hi));
  for (const DepthRow& r : d.lines) {
    d.ndc.series(c, r.column, r.nearNdc, zRowColour(r.zRow), 0);
    d.ndc.series(c, r.column, r.farNdc, zRowColour(r.zRow), 1.2);
  }
  c.unclip();
  d.ndc.draw(c, "NDC z of the frustum's near and far (kept: shaded)", "");

  const Axes& a = d.distance;
  c.clip(rectangle(a.lo, a.hi));
  c.polyline({a(0, v.near), a(d.pixels, v.near)}, kGrey, 0.3, false, 0.6);
  c.polyline({a(0, v.far), a(d.pixels, v.far)}, kGrey, 0.3, false, 0.6);
  for (const DepthRow& r : d.lines) {
    a.series(c, r.column, r.effectiveNear, zRowColour(r.zRow), 0);
    a.series(c, r.column, r.effectiveFar, zRowColour(r.zRow), 1.2);
  }
  c.unclip();
  c.text("frustum near", a(d.pixels, v.near) + dvec2(-1, 1), kSmall, kGrey, 1.0);
  c.text("frustum far", a(d.pixels, v.far) + dvec2(-1, 1), kSmall, kGrey, 1.0);
  // Where nothing is clipped as far: a bar above the panel per z row, one per run.
  double lane = 1.0;
  for (const DepthRow& r : d.lines) {
    for (size_t i = 0; i < r.column.size();) {
      if (!std::isinf(r.effectiveFar[i])) {
        ++i;
        continue;
      }
      size_t j = i;
      while (j < r.column.size() && std::isinf(r.effectiveFar[j]))
        ++j;
      c.polyline({a(r.column[i] - 0.5, a.y1) + dvec2(0, lane),
                  a(r.column[j - 1] + 0.5, a.y1) + dvec2(0, lane)},
                 zRowColour(r.zRow), 0.8);
      i = j;
    }
    lane += 1.2;
  }
  a.draw(c, "", xLabel);
  c.text("distance clipped as near and far, m (bars: far unbounded)", {a.lo.x, a.hi.y + 5.5},
         kSmall, kInk);
}

SetupFigure depthFigure(const SiteProjection& sp, int row) {
  const Viewing v = sp.viewing;
  const glm::ivec2 res = sp.projector->parameters().resolution;
  const int column = res.x / 2;
  SetupFigure f;
  f.name = "depth";
  f.title =
      fmt::format("4  Depth under each z row (keystone = {}), along projector row {} and column {}",
                  projection::toString(sp.keystone.mode), row, column);
  f.sizeMm = {270, 180};
  DepthPanels along[2];
  along[0].heading = fmt::format("along row {} (of {}, 0 at the bottom)", row, res.y);
  along[0].lines = depthAlongRow(sp, row);
  along[0].pixels = res.x;
  along[1].heading = fmt::format("along column {} (of {}), bottom to top", column, res.x);
  along[1].lines = depthAlongColumn(sp, column);
  along[1].pixels = res.y;

  double ndcLo = -1.1, ndcHi = 1.1, farHi = v.far;
  for (const DepthPanels& d : along)
    for (const DepthRow& r : d.lines)
      for (size_t i = 0; i < r.column.size(); ++i) {
        if (std::isfinite(r.nearNdc[i]))
          ndcLo = std::min(ndcLo, r.nearNdc[i]);
        if (std::isfinite(r.farNdc[i]))
          ndcHi = std::max(ndcHi, r.farNdc[i]);
        if (std::isfinite(r.effectiveFar[i]))
          farHi = std::max(farHi, r.effectiveFar[i]);
      }
  ndcLo = std::max(ndcLo - 0.05, -4.0);
  ndcHi = std::min(ndcHi + 0.05, 4.0);
  farHi = std::min(1.12 * farHi, 4.0 * v.far);
  const double panelW = 0.5 * (f.sizeMm.x - 2 * 22 - 14);
  for (int k = 0; k < 2; ++k) {
    const double x0 = 22 + k * (panelW + 14 + 10);
    along[k].ndc = {{x0, 104}, {x0 + panelW - 10, f.sizeMm.y - 34}, 0, along[k].pixels, ndcLo,
                    ndcHi};
    along[k].distance = {{x0, 42}, {x0 + panelW - 10, 86}, 0, along[k].pixels, 0, farHi};
  }

  for (size_t z = 0; z < along[0].lines.size(); ++z) {
    std::string v2 = fmt::format("{}:", projection::toString(along[0].lines[z].zRow));
    for (const DepthPanels& d : along) {
      const DepthRow& r = d.lines[z];
      double nLo = std::numeric_limits<double>::infinity(), nHi = -nLo, fLo = nLo, fHi = -nLo;
      size_t unbounded = 0;
      for (size_t i = 0; i < r.column.size(); ++i) {
        nLo = std::min(nLo, r.nearNdc[i]);
        nHi = std::max(nHi, r.nearNdc[i]);
        fLo = std::min(fLo, r.farNdc[i]);
        fHi = std::max(fHi, r.farNdc[i]);
        unbounded += std::isinf(r.effectiveFar[i]) ? 1 : 0;
      }
      v2 += fmt::format(
          "{} near at NDC z {:.4f} .. {:.4f}, far {:.4f} .. {:.4f}, far unbounded at {} of {}",
          &d == &along[0] ? " row:" : "; column:", nLo, nHi, fLo, fHi, unbounded, r.column.size());
    }
    f.values.push_back(v2);
  }

  f.draw = [=](Canvas& c) {
    title(c, f);
    double lx = 24;
    for (const DepthRow& r : along[0].lines) {
      const Rgb colour = zRowColour(r.zRow);
      c.polyline({{lx, f.sizeMm.y - 18}, {lx + 8, f.sizeMm.y - 18}}, colour, 0.6);
      c.text(std::string(projection::toString(r.zRow)), {lx + 10, f.sizeMm.y - 19}, kSmall, colour);
      lx += 38;
    }
    c.text("near solid, far dashed", {lx + 4, f.sizeMm.y - 19}, kSmall, kGrey);
    drawDepthPanels(c, along[0], v, "projector pixel column");
    drawDepthPanels(c, along[1], v, "projector pixel row");
    for (size_t i = 0; i < f.values.size(); ++i)
      c.text(f.values[i], {10, 24 - 4.0 * static_cast<double>(i)}, 2.4, kInk);
  };
  return f;
}

} // namespace

namespace {

// Depth under each z row at pixel centres pixel(0), pixel(1), ..., pixel(count - 1).
template <class Pixel>
std::vector<DepthRow> depthAlong(const SiteProjection& sp, int count, Pixel pixel) {
  const projection::ProjectorModel& pm = *sp.projector;
  std::vector<DepthRow> out;
  for (projection::ZRow z :
       {projection::ZRow::Paper, projection::ZRow::Normalised, projection::ZRow::NearExact}) {
    dmat4 K;
    try {
      K = projection::withZRow(sp.keystone.matrix, z, sp.viewing, "keystone");
    } catch (const projection::SetupError&) {
      continue;
    }
    DepthRow r;
    r.zRow = z;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int i = 0; i < count; ++i) {
      const auto d = projection::depthAt(K, sp.viewing, pm.pixelToNdc(pixel(i)));
      r.column.push_back(i + 0.5);
      r.nearNdc.push_back(d ? d->nearNdc : nan);
      r.farNdc.push_back(d ? d->farNdc : nan);
      r.effectiveNear.push_back(d ? d->effectiveNear : nan);
      r.effectiveFar.push_back(d ? d->effectiveFar : nan);
    }
    out.push_back(std::move(r));
  }
  return out;
}

} // namespace

std::vector<DepthRow> depthAlongRow(const SiteProjection& sp, int row) {
  return depthAlong(sp, sp.projector->parameters().resolution.x,
                    [row](int i) { return dvec2(i + 0.5, row + 0.5); });
}

std::vector<DepthRow> depthAlongColumn(const SiteProjection& sp, int column) {
  return depthAlong(sp, sp.projector->parameters().resolution.y,
                    [column](int j) { return dvec2(column + 0.5, j + 0.5); });
}

std::vector<SetupFigure> setupFigures(const SiteProjection& sp, const FigureOptions& options) {
  std::vector<SetupFigure> out;
  out.push_back(overview(sp));
  if (!sp.projector)
    return out;
  const int rows = sp.projector->parameters().resolution.y;
  const int row = options.row.value_or(rows / 2);
  if (row < 0 || row >= rows)
    throw projection::InputError(
        "<command line>", 0, "--row",
        fmt::format("must be a projector image row, 0 to {} (got {})", rows - 1, row));
  if (auto side = sideView(sp))
    out.push_back(std::move(*side));
  out.push_back(prewarp(sp));
  out.push_back(depthFigure(sp, row));
  return out;
}

void writeFigure(const SetupFigure& figure, const std::string& path, Format format, double dpi) {
  Canvas c(path, format, figure.sizeMm, dpi);
  figure.draw(c);
  c.finish();
}

} // namespace figures
