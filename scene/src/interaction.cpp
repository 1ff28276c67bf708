#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include <projection/errors.h>
#include <scene/interaction.h>

namespace scene {

std::string_view defaultTemplateText(); // generated from templates/gustavianum.toml

namespace {

using projection::TomlFields;

constexpr double kPi = std::numbers::pi;

const toml::node& nodeOf(const TomlFields& f, std::string_view key) {
  const toml::node* n = f.find(key, false);
  return n != nullptr ? *n : static_cast<const toml::node&>(f.raw());
}

glm::dvec2 point(const TomlFields& f, std::string_view key) {
  const std::optional<glm::dvec2> p = f.optionalVec2(key);
  if (!p)
    f.find(key, true); // throws: missing
  return *p;
}

double positive(const TomlFields& f, std::string_view key, double hi) {
  f.find(key, true);
  const double v = f.numberIn(key, 0.0, hi, 0.0);
  if (!(v > 0.0))
    f.fail(nodeOf(f, key), f.field(key), "must be above 0");
  return v;
}

PhantomObject objectOf(const TomlFields& f) {
  const std::optional<std::string> name = f.optionalString("object");
  if (!name)
    f.find("object", true);
  const std::optional<PhantomObject> o = parsePhantomObject(*name);
  if (!o)
    f.fail(nodeOf(f, "object"), f.field("object"),
           fmt::format("unknown phantom object \"{}\" (expected one of: {})", *name,
                       phantomObjectNames()));
  return *o;
}

// The icon's extent must lie on the sheet.
void onSheet(const TomlFields& f, std::string_view key, glm::dvec2 lo, glm::dvec2 hi,
             glm::dvec2 size) {
  if (lo.x < 0.0 || lo.y < 0.0 || hi.x > size.x || hi.y > size.y)
    f.fail(nodeOf(f, key), f.field(key),
           fmt::format("the icon reaches [{:g}, {:g}] to [{:g}, {:g}] mm, off the sheet of "
                       "{:g} x {:g} mm",
                       lo.x, lo.y, hi.x, hi.y, size.x, size.y));
}

TemplateIcon lineIcon(const TomlFields& f, IconKind kind, glm::dvec2 size) {
  TemplateIcon icon;
  icon.kind = kind;
  icon.start = point(f, "start");
  icon.end = point(f, "end");
  if (glm::length(icon.end - icon.start) < 1.0)
    f.fail(nodeOf(f, "end"), f.field("end"), "must be at least 1 mm from start");
  icon.captureMm = positive(f, "capture_mm", kMaxSheetMm);
  onSheet(f, "start", glm::min(icon.start, icon.end), glm::max(icon.start, icon.end), size);
  return icon;
}

TemplateIcon circleIcon(const TomlFields& f, IconKind kind, glm::dvec2 size) {
  TemplateIcon icon;
  icon.kind = kind;
  icon.centre = point(f, "centre");
  icon.radiusMm = positive(f, "radius_mm", kMaxSheetMm);
  onSheet(f, "centre", icon.centre - icon.radiusMm, icon.centre + icon.radiusMm, size);
  return icon;
}

TemplateIcon galleryIcon(const TomlFields& f, projection::FieldLines& lines, glm::dvec2 size) {
  f.allowOnly({"centre", "theatre_centre", "sheet_up", "metres_per_mm", "ring"});
  TemplateIcon icon;
  icon.kind = IconKind::Viewpoint;
  icon.name = "gallery";
  icon.centre = point(f, "centre");
  icon.theatreCentre = f.optionalVec2("theatre_centre").value_or(glm::dvec2(0.0));
  const glm::dvec2 up = f.optionalVec2("sheet_up").value_or(glm::dvec2(0.0, 1.0));
  if (glm::length(up) < 1e-9)
    f.fail(nodeOf(f, "sheet_up"), f.field("sheet_up"), "must not be zero");
  icon.sheetUp = glm::normalize(up);
  icon.metresPerMm = positive(f, "metres_per_mm", 1e3);
  const toml::node* rings = f.find("ring", true);
  const toml::array* list = rings->as_array();
  if (list == nullptr || list->empty() || !list->is_array_of_tables())
    f.fail(*rings, f.field("ring"), "must be one or more [[gallery.ring]] tables");
  if (list->size() > kMaxGalleryRings)
    f.fail(*rings, f.field("ring"),
           fmt::format("at most {} rings (got {})", kMaxGalleryRings, list->size()));
  for (size_t i = 0; i < list->size(); ++i) {
    const toml::table& t = *list->get(i)->as_table();
    TomlFields r(f.file(), lines, t, fmt::format("gallery.ring[{}]", i));
    r.allowOnly({"name", "inner_m", "outer_m", "eye_height_m"});
    GalleryRing ring;
    ring.name = r.optionalString("name").value_or(fmt::format("ring {}", i + 1));
    r.find("inner_m", true);
    ring.innerM = r.numberIn("inner_m", 0.0, 1e4, 0.0);
    ring.outerM = positive(r, "outer_m", 1e4);
    if (!(ring.outerM > ring.innerM))
      r.fail(nodeOf(r, "outer_m"), r.field("outer_m"),
             fmt::format("must be above inner_m ({:g})", ring.innerM));
    if (!icon.rings.empty() && ring.innerM < icon.rings.back().outerM)
      r.fail(nodeOf(r, "inner_m"), r.field("inner_m"),
             fmt::format("must not be inside the ring before (its outer_m is {:g})",
                         icon.rings.back().outerM));
    r.find("eye_height_m", true);
    ring.eyeHeightM = r.numberIn("eye_height_m", -1e4, 1e4, 0.0);
    icon.rings.push_back(std::move(ring));
  }
  icon.radiusMm = icon.rings.back().outerM / icon.metresPerMm;
  onSheet(f, "centre", icon.centre - icon.radiusMm, icon.centre + icon.radiusMm, size);
  return icon;
}

} // namespace

std::string_view iconKindName(IconKind kind) {
  switch (kind) {
  case IconKind::Peel:
    return "peel";
  case IconKind::Lateral:
    return "lateral";
  case IconKind::Turntable:
    return "turntable";
  case IconKind::Viewpoint:
    return "viewpoint";
  case IconKind::Popup:
    return "popup";
  }
  return "?";
}

const TemplateIcon* DigitiserTemplate::find(IconKind kind) const {
  for (const TemplateIcon& i : icons)
    if (i.kind == kind)
      return &i;
  return nullptr;
}

const TemplateIcon* DigitiserTemplate::find(std::string_view name) const {
  for (const TemplateIcon& i : icons)
    if (i.name == name)
      return &i;
  return nullptr;
}

DigitiserTemplate parseTemplate(std::string_view text, const std::string& file) {
  DigitiserTemplate tpl;
  tpl.file = file;
  const toml::table root = projection::parseToml(text, file);
  TomlFields top(file, tpl.lines, root, "");
  top.allowOnly({"title", "size_mm", "peel", "lateral", "turntable", "gallery", "popup"});
  tpl.title = top.optionalString("title").value_or("");
  tpl.sizeMm = point(top, "size_mm");
  if (!(tpl.sizeMm.x >= 10.0 && tpl.sizeMm.y >= 10.0 && tpl.sizeMm.x <= kMaxSheetMm &&
        tpl.sizeMm.y <= kMaxSheetMm))
    top.fail(nodeOf(top, "size_mm"), "size_mm",
             fmt::format("must be within [10, {:g}] mm each", kMaxSheetMm));

  // The icons an array of tables holds: [[peel]], [[popup]].
  auto each = [&](std::string_view key, auto&& add) {
    const toml::node* n = top.find(key, false);
    if (n == nullptr)
      return;
    const toml::array* list = n->as_array();
    if (list == nullptr || !list->is_array_of_tables())
      top.fail(*n, std::string(key), fmt::format("must be [[{}]] tables", key));
    if (list->size() > size_t(kPhantomObjects))
      top.fail(*n, std::string(key), fmt::format("at most {} tables", kPhantomObjects));
    for (size_t i = 0; i < list->size(); ++i) {
      const toml::table& t = *list->get(i)->as_table();
      TomlFields f(file, tpl.lines, t, fmt::format("{}[{}]", key, i));
      add(f);
    }
  };
  each("peel", [&](const TomlFields& f) {
    f.allowOnly({"object", "name", "start", "end", "capture_mm"});
    TemplateIcon icon = lineIcon(f, IconKind::Peel, tpl.sizeMm);
    icon.object = objectOf(f);
    icon.name = f.optionalString("name").value_or(
        std::string(phantomObjects()[static_cast<size_t>(*icon.object)].name));
    for (const TemplateIcon& o : tpl.icons)
      if (o.object == icon.object)
        f.fail(nodeOf(f, "object"), f.field("object"),
               fmt::format("\"{}\" has a peel icon already", o.name));
    tpl.icons.push_back(std::move(icon));
  });
  if (const toml::table* t = top.table("lateral", false)) {
    TomlFields f(file, tpl.lines, *t, "lateral");
    f.allowOnly({"start", "end", "capture_mm"});
    TemplateIcon icon = lineIcon(f, IconKind::Lateral, tpl.sizeMm);
    icon.name = "lateral";
    tpl.icons.push_back(std::move(icon));
  }
  if (const toml::table* t = top.table("turntable", false)) {
    TomlFields f(file, tpl.lines, *t, "turntable");
    f.allowOnly({"centre", "radius_mm", "capture_mm"});
    TemplateIcon icon = circleIcon(f, IconKind::Turntable, tpl.sizeMm);
    icon.captureMm = positive(f, "capture_mm", kMaxSheetMm);
    icon.name = "turntable";
    tpl.icons.push_back(std::move(icon));
  }
  if (const toml::table* t = top.table("gallery", false)) {
    TomlFields f(file, tpl.lines, *t, "gallery");
    tpl.icons.push_back(galleryIcon(f, tpl.lines, tpl.sizeMm));
  }
  const size_t firstPopup = tpl.icons.size();
  each("popup", [&](const TomlFields& f) {
    f.allowOnly({"object", "name", "centre", "radius_mm"});
    TemplateIcon icon = circleIcon(f, IconKind::Popup, tpl.sizeMm);
    icon.object = objectOf(f);
    icon.name = f.optionalString("name").value_or(
        std::string(phantomObjects()[static_cast<size_t>(*icon.object)].name));
    for (size_t i = firstPopup; i < tpl.icons.size(); ++i)
      if (tpl.icons[i].object == icon.object)
        f.fail(nodeOf(f, "object"), f.field("object"),
               fmt::format("\"{}\" has a pop-up circle already", tpl.icons[i].name));
    tpl.icons.push_back(std::move(icon));
  });
  // Names are how scripts, the JSON and the state speak of icons: one each.
  for (size_t i = 0; i < tpl.icons.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (tpl.icons[i].name == tpl.icons[j].name)
        throw projection::InputError(
            file, 0, "name",
            fmt::format("two icons are named \"{}\" (give one a name = \"...\")",
                        tpl.icons[i].name));
  if (tpl.icons.empty())
    throw projection::InputError(file, 0, "",
                                 "the template has no icon ([[peel]], [lateral], [turntable], "
                                 "[gallery] or [[popup]])");
  return tpl;
}

DigitiserTemplate loadTemplate(const std::string& path) {
  return parseTemplate(projection::readTextFile(path, "template file"), path);
}

DigitiserTemplate defaultTemplate() {
  return parseTemplate(defaultTemplateText(), "templates/gustavianum.toml");
}

double fractionAlong(glm::dvec2 start, glm::dvec2 end, glm::dvec2 p) {
  const glm::dvec2 d = end - start;
  const double len2 = glm::dot(d, d);
  if (!(len2 > 0.0))
    return 0.0;
  return std::clamp(glm::dot(p - start, d) / len2, 0.0, 1.0);
}

double distanceToSegment(glm::dvec2 start, glm::dvec2 end, glm::dvec2 p) {
  const double f = fractionAlong(start, end, p);
  return glm::length(p - (start + f * (end - start)));
}

std::optional<double> turntableAngle(glm::dvec2 centre, glm::dvec2 p) {
  const glm::dvec2 d = p - centre;
  if (glm::length(d) < 0.5)
    return std::nullopt;
  // From up (0, 1), counter-clockwise: left of the centre is +90.
  const double deg = std::atan2(-d.x, d.y) * 180.0 / kPi;
  return deg == -180.0 ? 180.0 : deg;
}

std::optional<glm::dvec3> galleryEye(const TemplateIcon& g, glm::dvec2 p) {
  const glm::dvec2 d = p - g.centre; // sheet mm: x right, y up
  const double metres = glm::length(d) * g.metresPerMm;
  for (const GalleryRing& ring : g.rings)
    if (metres >= ring.innerM && metres <= ring.outerM) {
      // The sheet's right seen from above (z up) is sheet_up turned clockwise.
      const glm::dvec2 right(g.sheetUp.y, -g.sheetUp.x);
      const glm::dvec2 xy = g.theatreCentre + g.metresPerMm * (d.x * right + d.y * g.sheetUp);
      return glm::dvec3(xy, ring.eyeHeightM);
    }
  return std::nullopt;
}

double iconDistance(const TemplateIcon& icon, glm::dvec2 p) {
  switch (icon.kind) {
  case IconKind::Peel:
  case IconKind::Lateral:
    return distanceToSegment(icon.start, icon.end, p);
  case IconKind::Turntable: // outside the dial (its capture distance applies), or the circles
  case IconKind::Viewpoint:
  case IconKind::Popup:
    return std::max(0.0, glm::length(p - icon.centre) - icon.radiusMm);
  }
  return 0.0;
}

std::optional<size_t> iconAt(const DigitiserTemplate& tpl, glm::dvec2 p) {
  std::optional<size_t> best;
  double bestDistance = 0.0;
  for (size_t i = 0; i < tpl.icons.size(); ++i) {
    const TemplateIcon& icon = tpl.icons[i];
    const double d = iconDistance(icon, p);
    const double capture =
        (icon.kind == IconKind::Popup || icon.kind == IconKind::Viewpoint) ? 0.0 : icon.captureMm;
    if (d <= capture && (!best || d < bestDistance)) {
      best = i;
      bestDistance = d;
    }
  }
  return best;
}

PenEffect applyPen(const DigitiserTemplate& tpl, InteractionState& s, const PenSample& pen) {
  PenEffect effect;
  if (!pen.down) {
    s.penDown = false;
    s.stroke.reset();
    return effect;
  }
  const bool fresh = !s.penDown;
  s.penDown = true;
  if (fresh)
    s.stroke = iconAt(tpl, pen.mm);
  if (!s.stroke || *s.stroke >= tpl.icons.size())
    return effect;
  const TemplateIcon& icon = tpl.icons[*s.stroke];
  switch (icon.kind) {
  case IconKind::Peel: {
    double& peel = s.pose.peel[static_cast<size_t>(*icon.object)];
    const double f = fractionAlong(icon.start, icon.end, pen.mm);
    if (f != peel) {
      peel = f;
      effect.changed |= PenEffect::Peel;
      effect.peeled = icon.object;
    }
    break;
  }
  case IconKind::Lateral: {
    const double f = fractionAlong(icon.start, icon.end, pen.mm);
    if (f != s.pose.lateral) {
      s.pose.lateral = f;
      effect.changed |= PenEffect::Lateral;
    }
    break;
  }
  case IconKind::Turntable:
    if (const std::optional<double> a = turntableAngle(icon.centre, pen.mm);
        a && *a != s.pose.turntableDeg) {
      s.pose.turntableDeg = *a;
      effect.changed |= PenEffect::Turntable;
    }
    break;
  case IconKind::Viewpoint:
    if (const std::optional<glm::dvec3> eye = galleryEye(icon, pen.mm); eye && *eye != s.eye) {
      s.eye = *eye;
      effect.changed |= PenEffect::Eye;
    }
    break;
  case IconKind::Popup:
    if (fresh) {
      s.popupWanted = s.popupWanted == icon.object ? std::nullopt : icon.object;
      effect.changed |= PenEffect::Popup;
    }
    break;
  }
  return effect;
}

bool advance(InteractionState& s, double dt) {
  if (!(dt > 0.0))
    return false;
  const double step = dt / kPopupSeconds;
  PhantomPose& p = s.pose;
  if (p.popup && p.popup != s.popupWanted) { // the one out goes back first
    p.popupT = std::max(0.0, p.popupT - step);
    if (p.popupT == 0.0)
      p.popup = s.popupWanted;
    return true;
  }
  if (!p.popup && s.popupWanted) {
    p.popup = s.popupWanted;
    p.popupT = 0.0;
  }
  if (p.popup && p.popupT < 1.0) {
    p.popupT = std::min(1.0, p.popupT + step);
    return true;
  }
  return false;
}

} // namespace scene
