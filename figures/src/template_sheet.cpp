#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <figures/template_sheet.h>
#include <fmt/format.h>

namespace figures {
namespace {

using glm::dvec2;
using scene::IconKind;
using scene::TemplateIcon;

constexpr Rgb kInk{0.12, 0.12, 0.12};
constexpr Rgb kGrey{0.55, 0.55, 0.55};
constexpr Rgb kReference{0.0, 0.6, 0.25}; // the mathematical lines of reference (Fig. 8)
constexpr Rgb kStroke{0.75, 0.1, 0.1};    // the strokes to make

Rgb lighter(const glm::vec4& c, double towardsWhite) {
  auto mix = [&](double v) { return v + (1.0 - v) * towardsWhite; };
  return {mix(c.r), mix(c.g), mix(c.b)};
}

Rgb materialOf(scene::PhantomObject o, double towardsWhite) {
  return lighter(scene::phantomObjects()[static_cast<size_t>(o)].material.color, towardsWhite);
}

// A wrapped body seen from above, feet at `feet`, top of the head at `head`: half-widths
// along the axis as fractions of its length.
std::vector<dvec2> mummyOutline(dvec2 feet, dvec2 head) {
  static constexpr std::array<std::array<double, 2>, 13> kProfile = {{{0.00, 0.045},
                                                                      {0.04, 0.060},
                                                                      {0.20, 0.070},
                                                                      {0.35, 0.090},
                                                                      {0.50, 0.115},
                                                                      {0.68, 0.135},
                                                                      {0.76, 0.130},
                                                                      {0.80, 0.075},
                                                                      {0.83, 0.068},
                                                                      {0.87, 0.085},
                                                                      {0.93, 0.080},
                                                                      {0.97, 0.055},
                                                                      {1.00, 0.000}}};
  const dvec2 axis = head - feet;
  const double length = glm::length(axis);
  const dvec2 a = axis / length, right(a.y, -a.x);
  std::vector<dvec2> pts;
  for (const auto& [s, w] : kProfile)
    pts.push_back(feet + s * axis + w * length * right);
  for (auto it = kProfile.rbegin(); it != kProfile.rend(); ++it)
    if ((*it)[1] > 0.0)
      pts.push_back(feet + (*it)[0] * axis - (*it)[1] * length * right);
  return pts;
}

// The lines at the capture distance either side of a line icon, dashed.
void captureBand(Canvas& c, const TemplateIcon& icon) {
  const dvec2 d = glm::normalize(icon.end - icon.start), n(-d.y, d.x);
  for (double side : {-1.0, 1.0})
    c.polyline({icon.start + side * icon.captureMm * n, icon.end + side * icon.captureMm * n},
               kGrey, 0.2, false, 1.2);
}

void peelIcon(Canvas& c, const TemplateIcon& icon) {
  c.polygon(mummyOutline(icon.start, icon.end), materialOf(*icon.object, 0.45), kInk, 0.35);
  captureBand(c, icon);
  c.polyline({icon.start, icon.end}, kReference, 0.5);
  const dvec2 d = glm::normalize(icon.end - icon.start);
  const double len = glm::length(icon.end - icon.start);
  const dvec2 side(d.y, -d.x);
  c.arrow(icon.start + 0.15 * len * d + 0.5 * icon.captureMm * side,
          icon.start + 0.85 * len * d + 0.5 * icon.captureMm * side, kStroke, 0.9, 4);
  const dvec2 below = glm::min(icon.start, icon.end) - dvec2(0, 7);
  c.text(fmt::format("peel the {}", icon.name), {icon.start.x, below.y}, 3.6, kInk, 0.5, true);
  c.text("draw from the feet to the head", {icon.start.x, below.y - 4.5}, 2.6, kInk, 0.5);
}

void lateralIcon(Canvas& c, const TemplateIcon& icon) {
  const dvec2 mid = 0.5 * (icon.start + icon.end), d = glm::normalize(icon.end - icon.start);
  const dvec2 up(-d.y, d.x); // the body's head, the line running from its -x side
  const double body = 1.6 * glm::length(icon.end - icon.start);
  c.polygon(mummyOutline(mid - 0.7 * body * up, mid + 0.3 * body * up),
            materialOf(scene::PhantomObject::Linen, 0.45), kInk, 0.35);
  captureBand(c, icon);
  c.polyline({icon.start, icon.end}, kReference, 0.5);
  c.arrow(icon.start - 0.5 * icon.captureMm * up, icon.end - 0.5 * icon.captureMm * up, kStroke,
          0.9, 4);
  const dvec2 top = mid + (0.3 * body + 5) * up;
  c.text("cut from the side", top + dvec2(0, 4), 3.6, kInk, 0.5, true);
  c.text("linen and skin together", top, 2.6, kInk, 0.5);
}

// The table as a rectangle: centre, its long axis `up` (unit), size (across, along).
void table(Canvas& c, dvec2 centre, dvec2 up, dvec2 size, Rgb fill) {
  const dvec2 right(up.y, -up.x);
  const dvec2 h = 0.5 * size.x * right, v = 0.5 * size.y * up;
  c.polygon({centre - h - v, centre + h - v, centre + h + v, centre - h + v}, fill, kInk, 0.3);
}

void turntableIcon(Canvas& c, const TemplateIcon& icon) {
  c.disc(icon.centre, icon.radiusMm, {0.93, 0.93, 0.93});
  c.circle(icon.centre, icon.radiusMm, kInk, 0.4);
  c.circle(icon.centre, icon.radiusMm + icon.captureMm, kGrey, 0.2, 1.2);
  for (int deg = 0; deg < 360; deg += 30) {
    const double a = deg * std::numbers::pi / 180.0, len = deg % 90 == 0 ? 4.0 : 2.0;
    const dvec2 dir(-std::sin(a), std::cos(a));
    c.polyline({icon.centre + (icon.radiusMm - len) * dir, icon.centre + icon.radiusMm * dir}, kInk,
               0.35);
  }
  table(c, icon.centre, {0, 1}, {0.45 * icon.radiusMm, 1.2 * icon.radiusMm},
        materialOf(scene::PhantomObject::Linen, 0.3));
  c.polyline({icon.centre, icon.centre + dvec2(0, icon.radiusMm)}, kReference, 0.5);
  c.arcArrow(icon.centre, icon.radiusMm + 0.5 * icon.captureMm, 15, 75, kStroke, 0.9);
  c.text("turn the table", icon.centre + dvec2(0, -icon.radiusMm - icon.captureMm - 5), 3.6, kInk,
         0.5, true);
  c.text("point anywhere near the dial",
         icon.centre + dvec2(0, -icon.radiusMm - icon.captureMm - 9.5), 2.6, kInk, 0.5);
}

void galleryIcon(Canvas& c, const TemplateIcon& g, const TableOnMap& tableOnMap) {
  const dvec2 right(g.sheetUp.y, -g.sheetUp.x);
  // Site (x, y) -> sheet mm.
  auto toSheet = [&](dvec2 site) {
    const dvec2 v = (site - g.theatreCentre) / g.metresPerMm;
    return g.centre + dvec2(glm::dot(v, right), glm::dot(v, g.sheetUp));
  };
  for (size_t i = 0; i < g.rings.size(); ++i) {
    const scene::GalleryRing& r = g.rings[i];
    const double shade = i % 2 == 0 ? 0.80 : 0.88;
    c.ring(g.centre, r.innerM / g.metresPerMm, r.outerM / g.metresPerMm, {shade, shade, 0.95});
    c.circle(g.centre, r.outerM / g.metresPerMm, kInk, 0.25);
    c.circle(g.centre, r.innerM / g.metresPerMm, kInk, 0.25);
  }
  // Each ring's label in its band under the centre, where the band runs across the sheet.
  for (const scene::GalleryRing& r : g.rings) {
    const double mid = 0.5 * (r.innerM + r.outerM) / g.metresPerMm;
    c.text(fmt::format("{}: eye {:.1f} m", r.name, r.eyeHeightM), g.centre + dvec2(0, -mid - 0.8),
           2.2, kInk, 0.5);
  }
  const dvec2 up = tableOnMap.upSite;
  const dvec2 upSheet = glm::normalize(dvec2(glm::dot(up, right), glm::dot(up, g.sheetUp)));
  table(c, toSheet(tableOnMap.centreSite), upSheet, tableOnMap.sizeM / g.metresPerMm,
        materialOf(scene::PhantomObject::Linen, 0.3));
  c.disc(g.centre, 0.6, kReference);
  const double outer = g.radiusMm;
  c.text("where do you stand?", g.centre + dvec2(0, outer + 9), 3.6, kInk, 0.5, true);
  c.text("point at your place in the galleries", g.centre + dvec2(0, outer + 4.5), 2.6, kInk, 0.5);
  c.text("head end of the table",
         toSheet(tableOnMap.centreSite) +
             (0.5 * tableOnMap.sizeM.y / g.metresPerMm + 2.5) * upSheet,
         2.2, kInk, 0.5);
}

void popupIcon(Canvas& c, const TemplateIcon& icon) {
  c.disc(icon.centre, icon.radiusMm, materialOf(*icon.object, 0.35));
  c.circle(icon.centre, icon.radiusMm, kInk, 0.4);
  c.text(icon.name, icon.centre + dvec2(0, -1.2), 3.4, kInk, 0.5, true);
}

} // namespace

TableOnMap tableOf(const projection::ViewingInput& v) {
  TableOnMap t;
  t.centreSite = dvec2(v.window.centre);
  const dvec2 up(v.window.up);
  if (glm::length(up) > 1e-9) // a window seen from above; one standing upright keeps +y
    t.upSite = glm::normalize(up);
  t.sizeM = {v.window.width, v.window.height};
  return t;
}

namespace {

void drawSheet(Canvas& c, const scene::DigitiserTemplate& tpl, const TableOnMap& tableOnMap) {
  const dvec2 size = tpl.sizeMm;
  c.polyline({{1, 1}, {size.x - 1, 1}, {size.x - 1, size.y - 1}, {1, size.y - 1}}, kGrey, 0.3,
             true);
  if (!tpl.title.empty())
    c.text(tpl.title, {8, size.y - 10}, 5.0, kInk, 0, true);
  double popupTop = -1;
  for (const TemplateIcon& icon : tpl.icons) {
    switch (icon.kind) {
    case IconKind::Peel:
      peelIcon(c, icon);
      break;
    case IconKind::Lateral:
      lateralIcon(c, icon);
      break;
    case IconKind::Turntable:
      turntableIcon(c, icon);
      break;
    case IconKind::Viewpoint:
      galleryIcon(c, icon, tableOnMap);
      break;
    case IconKind::Popup:
      popupIcon(c, icon);
      popupTop = std::max(popupTop, icon.centre.y + icon.radiusMm);
      break;
    }
  }
  if (popupTop >= 0) {
    // One caption over the row of pop-up circles.
    double lo = size.x, hi = 0;
    for (const TemplateIcon& icon : tpl.icons)
      if (icon.kind == IconKind::Popup) {
        lo = std::min(lo, icon.centre.x - icon.radiusMm);
        hi = std::max(hi, icon.centre.x + icon.radiusMm);
      }
    c.text("show it: point inside a circle (again: back)", {0.5 * (lo + hi), popupTop + 3}, 2.6,
           kInk, 0.5);
  }
  // A scale bar: the sheet must be printed at its size for the tablet's mapping to hold.
  c.polyline({{8, 6}, {58, 6}}, kInk, 0.4);
  for (double x : {8.0, 58.0})
    c.polyline({{x, 4.5}, {x, 7.5}}, kInk, 0.4);
  c.text(fmt::format("50 mm: print at 100 % ({:g} x {:g} mm)", size.x, size.y), {62, 5}, 2.4, kInk);
}

} // namespace

void drawTemplate(const scene::DigitiserTemplate& tpl, const std::string& path, Format format,
                  double dpi, const TableOnMap& tableOnMap) {
  Canvas c(path, format, tpl.sizeMm, dpi);
  drawSheet(c, tpl, tableOnMap);
  c.finish();
}

SheetImage templateImage(const scene::DigitiserTemplate& tpl, double dpi,
                         const TableOnMap& tableOnMap) {
  Canvas c(tpl.sizeMm, dpi);
  drawSheet(c, tpl, tableOnMap);
  SheetImage im;
  im.rgba = c.pixels(im.width, im.height);
  return im;
}

} // namespace figures
