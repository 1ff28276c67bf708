// The digitiser template and stroke interpretation (paper section 3.3): the shipped
// template, every bad input, and what strokes do, all without a window.
#include <cmath>

#include <catch2/catch.hpp>

#include <projection/errors.h>
#include <projection/site.h>
#include <scene/interaction.h>

#include "test_util.h"

using namespace scene;

namespace {

const TemplateIcon& icon(const DigitiserTemplate& t, std::string_view name) {
  const TemplateIcon* i = t.find(name);
  REQUIRE(i != nullptr);
  return *i;
}

// A stroke: the pen comes down at the first point, moves through the others, is lifted.
std::vector<PenEffect> stroke(const DigitiserTemplate& t, InteractionState& s,
                              const std::vector<glm::dvec2>& points) {
  std::vector<PenEffect> effects;
  double time = 0;
  for (const glm::dvec2& p : points)
    effects.push_back(applyPen(t, s, {time += 0.01, p, true}));
  applyPen(t, s, {time + 0.01, points.back(), false});
  return effects;
}

} // namespace

TEST_CASE("templates/gustavianum.toml is the built-in template and reaches the site's eye",
          "[scene][interaction]") {
  const DigitiserTemplate shipped =
      loadTemplate(std::string(RTB_SOURCE_DIR) + "/templates/gustavianum.toml");
  const DigitiserTemplate builtIn = defaultTemplate();
  REQUIRE(shipped.icons.size() == builtIn.icons.size());
  REQUIRE(shipped.sizeMm == glm::dvec2(297, 210));
  const char* names[] = {"linen",   "skin",  "lateral", "turntable",
                         "gallery", "chest", "liver",   "skull"};
  REQUIRE(shipped.icons.size() == std::size(names));
  for (size_t i = 0; i < std::size(names); ++i) {
    REQUIRE(shipped.icons[i].name == names[i]);
    REQUIRE(builtIn.icons[i].name == names[i]);
  }
  // The site's default visitor can be chosen on the gallery map: the point of the map
  // under the default eye gives back an eye within the map's reading of it (the eye's
  // height is its ring's).
  const glm::dvec3 siteEye = projection::defaultSite().viewing.eye;
  const TemplateIcon& g = icon(shipped, "gallery");
  const glm::dvec2 onSheet = g.centre + glm::dvec2(siteEye) / g.metresPerMm;
  const std::optional<glm::dvec3> eye = galleryEye(g, onSheet);
  REQUIRE(eye);
  REQUIRE(eye->x == Approx(siteEye.x).margin(1e-12));
  REQUIRE(eye->y == Approx(siteEye.y).margin(1e-12));
  REQUIRE(eye->z == siteEye.z);
}

TEST_CASE("a stroke beside a peel line sets the fraction of the pen projected onto it",
          "[scene][interaction]") {
  const DigitiserTemplate t = defaultTemplate();
  const TemplateIcon& linen = icon(t, "linen"); // (32, 40) -> (32, 170), capture 12
  InteractionState s;
  // 10 mm beside the line, from a quarter to three quarters of the way.
  const std::vector<PenEffect> e =
      stroke(t, s, {{42, 40 + 0.25 * 130}, {41, 40 + 0.5 * 130}, {43, 40 + 0.75 * 130}});
  REQUIRE(s.pose.peel[size_t(PhantomObject::Linen)] == Approx(0.75).epsilon(1e-12));
  for (const PenEffect& x : e) {
    REQUIRE(x.changed == PenEffect::Peel);
    REQUIRE(x.peeled == PhantomObject::Linen);
    REQUIRE(x.planeMoved());
  }
  // Beyond the ends: clamped; the stroke keeps its icon when it wanders off the line.
  stroke(t, s, {{30, 60}, {80 - 14, 400}});
  REQUIRE(s.pose.peel[size_t(PhantomObject::Linen)] == 1.0);
  stroke(t, s, {{30, 60}, {32, -50}});
  REQUIRE(s.pose.peel[size_t(PhantomObject::Linen)] == 0.0);
  // Just outside the capture distance: nothing happens.
  InteractionState other;
  stroke(t, other, {{linen.start.x - 12.5, 100}, {linen.start.x - 12.5, 150}});
  REQUIRE(other.pose.peel[size_t(PhantomObject::Linen)] == 0.0);
  REQUIRE(!other.stroke);
  // The skin's icon drives the skin alone; the lateral icon the shared plane.
  stroke(t, s, {{82, 40}, {80, 40 + 0.4 * 130}});
  REQUIRE(s.pose.peel[size_t(PhantomObject::Skin)] == Approx(0.4));
  REQUIRE(s.pose.peel[size_t(PhantomObject::Linen)] == 0.0);
  const std::vector<PenEffect> lat = stroke(t, s, {{116, 125}, {116 + 0.3 * 48, 137}});
  REQUIRE(s.pose.lateral == Approx(0.3));
  REQUIRE(lat.back().changed == PenEffect::Lateral);
  // A pen that hovers (not down) changes nothing.
  InteractionState hover;
  REQUIRE(applyPen(t, hover, {0, {32, 100}, false}).changed == 0);
  REQUIRE(hover.pose.peel[size_t(PhantomObject::Linen)] == 0.0);
}

TEST_CASE("the turntable angle is counter-clockwise from the sheet's up, and the gallery gives "
          "the eye of the ring hit",
          "[scene][interaction]") {
  const glm::dvec2 c(140, 48);
  REQUIRE(*turntableAngle(c, c + glm::dvec2(0, 10)) == Approx(0).margin(1e-12));
  REQUIRE(*turntableAngle(c, c + glm::dvec2(-10, 0)) == Approx(90));
  REQUIRE(*turntableAngle(c, c + glm::dvec2(10, 0)) == Approx(-90));
  REQUIRE(*turntableAngle(c, c + glm::dvec2(0, -10)) == Approx(180));
  REQUIRE(*turntableAngle(c, c + glm::dvec2(-10, 10)) == Approx(45));
  REQUIRE(!turntableAngle(c, c + glm::dvec2(0.2, 0.1)));
  const DigitiserTemplate t = defaultTemplate();
  InteractionState s;
  // Near the dial, outside it: counts; the angle follows the pen while it is down.
  stroke(t, s, {{140 + 28, 48}, {140 - 20, 48 + 20}});
  REQUIRE(s.pose.turntableDeg == Approx(45));
  InteractionState far;
  stroke(t, far, {{140 + 33, 48}});
  REQUIRE(far.pose.turntableDeg == 0.0);

  // The gallery: rings of 0.075 m a millimetre; the sheet's up is the site's +y.
  const TemplateIcon& g = icon(t, "gallery");
  const glm::dvec2 ring3 = g.centre + glm::dvec2(0, 2.65 / 0.075);
  const std::optional<glm::dvec3> up = galleryEye(g, ring3);
  REQUIRE(up);
  REQUIRE(up->x == Approx(0).margin(1e-12));
  REQUIRE(up->y == Approx(2.65));
  REQUIRE(up->z == 3.3);
  const std::optional<glm::dvec3> left = galleryEye(g, g.centre + glm::dvec2(-1.5 / 0.075, 0));
  REQUIRE(left);
  REQUIRE(left->x == Approx(-1.5));
  REQUIRE(left->y == Approx(0).margin(1e-12));
  REQUIRE(left->z == 2.3);
  REQUIRE(!galleryEye(g, g.centre + glm::dvec2(0, 1.0 / 0.075))); // the floor inside ring 1
  REQUIRE(!galleryEye(g, g.centre));
  // A map turned: the sheet's up along the site's +x, so the sheet's left is the site's +y.
  TemplateIcon turned = g;
  turned.sheetUp = {1, 0};
  turned.theatreCentre = {0.5, -0.25};
  const std::optional<glm::dvec3> e = galleryEye(turned, g.centre + glm::dvec2(-2.0 / 0.075, 0));
  REQUIRE(e);
  REQUIRE(e->x == Approx(0.5));
  REQUIRE(e->y == Approx(-0.25 + 2.0));
  // Through the state: a hit in ring 5 moves the eye; one between rings leaves it.
  s.eye = glm::dvec3(9);
  const std::vector<PenEffect> hit = stroke(t, s, {g.centre + glm::dvec2(3.6 / 0.075, 0)});
  REQUIRE(hit[0].changed == PenEffect::Eye);
  REQUIRE(s.eye.x == Approx(3.6));
  REQUIRE(s.eye.z == 4.3);
  REQUIRE(!hit[0].planeMoved());
}

TEST_CASE("a hit in a pop-up circle brings its object out, a second hit sends it back",
          "[scene][interaction]") {
  const DigitiserTemplate t = defaultTemplate();
  InteractionState s;
  const glm::dvec2 liver = icon(t, "liver").centre, skull = icon(t, "skull").centre;
  // Down and dragging inside the circle: one toggle, at the pen-down.
  const std::vector<PenEffect> e = stroke(t, s, {liver, liver + 2.0, liver + 4.0});
  REQUIRE(e[0].changed == PenEffect::Popup);
  REQUIRE(e[1].changed == 0);
  REQUIRE(s.popupWanted == PhantomObject::Liver);
  for (int i = 0; i < 10; ++i)
    advance(s, kPopupSeconds / 20);
  REQUIRE(s.pose.popup == PhantomObject::Liver);
  REQUIRE(s.pose.popupT == Approx(0.5));
  // Another object while the liver is half out: the liver goes back first.
  stroke(t, s, {skull});
  advance(s, kPopupSeconds / 4);
  REQUIRE(s.pose.popup == PhantomObject::Liver);
  REQUIRE(s.pose.popupT == Approx(0.25));
  advance(s, kPopupSeconds / 4);
  REQUIRE(s.pose.popup == PhantomObject::Skull);
  REQUIRE(s.pose.popupT == 0.0);
  while (advance(s, 0.1)) {
  }
  REQUIRE(s.pose.popupT == 1.0);
  // A second hit on the skull: back in, and nothing out.
  stroke(t, s, {skull + glm::dvec2(0, -12.5)});
  REQUIRE(!s.popupWanted);
  while (advance(s, 0.1)) {
  }
  REQUIRE(!s.pose.popup);
  REQUIRE(s.pose.popupT == 0.0);
  // Just outside the circle: nothing.
  stroke(t, s, {skull + glm::dvec2(13.5, 0)});
  REQUIRE(!s.popupWanted);
}

TEST_CASE("templates: every bad input names the file, line and field", "[scene][interaction]") {
  const std::string size = "size_mm = [297, 210]\n";
  const std::string peel = "[[peel]]\nobject = \"linen\"\nstart = [30, 40]\nend = [30, 170]\n"
                           "capture_mm = 12\n";
  struct Case {
    const char* what;
    std::string text;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"malformed", "size_mm = [297, 210\n", ""},
      {"unknown key", size + "colour = 3\n" + peel, "colour"},
      {"no size", peel, "size_mm"},
      {"size tiny", "size_mm = [5, 210]\n" + peel, "size_mm"},
      {"no icon", size, ""},
      {"peel unknown object",
       size + "[[peel]]\nobject = \"tail\"\nstart = [30, 40]\nend = [30, 170]\ncapture_mm = 12\n",
       "peel[0].object"},
      {"peel without capture",
       size + "[[peel]]\nobject = \"linen\"\nstart = [30, 40]\nend = [30, 170]\n",
       "peel[0].capture_mm"},
      {"peel capture negative",
       size + "[[peel]]\nobject = \"linen\"\nstart = [30, 40]\nend = [30, 170]\ncapture_mm = -1\n",
       "peel[0].capture_mm"},
      {"peel off the sheet",
       size + "[[peel]]\nobject = \"linen\"\nstart = [30, 40]\nend = [30, 270]\ncapture_mm = 1\n",
       "peel[0].start"},
      {"peel of no length",
       size + "[[peel]]\nobject = \"linen\"\nstart = [30, 40]\nend = [30.5, 40]\ncapture_mm = 1\n",
       "peel[0].end"},
      {"peel twice", size + peel + peel, "peel[1].object"},
      {"peel unknown key", size + peel + "speed = 1\n", "peel[0].speed"},
      {"peel not tables", size + "peel = 3\n", "peel"},
      {"start arity", size + "[lateral]\nstart = [1]\nend = [30, 40]\ncapture_mm = 3\n",
       "lateral.start"},
      {"start NaN", size + "[lateral]\nstart = [nan, 3]\nend = [30, 40]\ncapture_mm = 3\n",
       "lateral.start[0]"},
      {"turntable no radius", size + "[turntable]\ncentre = [50, 50]\ncapture_mm = 3\n",
       "turntable.radius_mm"},
      {"turntable off the sheet",
       size + "[turntable]\ncentre = [5, 50]\nradius_mm = 10\ncapture_mm = 3\n",
       "turntable.centre"},
      {"gallery without rings", size + "[gallery]\ncentre = [150, 100]\nmetres_per_mm = 0.1\n",
       "gallery.ring"},
      {"gallery ring inverted",
       size + "[gallery]\ncentre = [150, 100]\nmetres_per_mm = 0.1\n[[gallery.ring]]\n"
              "inner_m = 2\nouter_m = 1\neye_height_m = 3\n",
       "gallery.ring[0].outer_m"},
      {"gallery rings overlap",
       size + "[gallery]\ncentre = [150, 100]\nmetres_per_mm = 0.1\n[[gallery.ring]]\n"
              "inner_m = 1\nouter_m = 2\neye_height_m = 3\n[[gallery.ring]]\n"
              "inner_m = 1.5\nouter_m = 3\neye_height_m = 3\n",
       "gallery.ring[1].inner_m"},
      {"gallery ring without height",
       size + "[gallery]\ncentre = [150, 100]\nmetres_per_mm = 0.1\n[[gallery.ring]]\n"
              "inner_m = 1\nouter_m = 2\n",
       "gallery.ring[0].eye_height_m"},
      {"gallery off the sheet",
       size + "[gallery]\ncentre = [150, 100]\nmetres_per_mm = 0.01\n[[gallery.ring]]\n"
              "inner_m = 1\nouter_m = 2\neye_height_m = 3\n",
       "gallery.centre"},
      {"gallery up zero",
       size + "[gallery]\ncentre = [150, 100]\nsheet_up = [0, 0]\nmetres_per_mm = 0.1\n"
              "[[gallery.ring]]\ninner_m = 1\nouter_m = 2\neye_height_m = 3\n",
       "gallery.sheet_up"},
      {"popup twice",
       size + "[[popup]]\nobject = \"liver\"\ncentre = [50, 50]\nradius_mm = 5\n"
              "[[popup]]\nobject = \"liver\"\ncentre = [80, 50]\nradius_mm = 5\n",
       "popup[1].object"},
      {"names clash",
       size + peel + "[[popup]]\nobject = \"linen\"\ncentre = [80, 50]\nradius_mm = 5\n", "name"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    try {
      parseTemplate(c.text, "bad.toml");
      FAIL("accepted");
    } catch (const projection::InputError& e) {
      INFO(e.what());
      REQUIRE(e.file() == "bad.toml");
      REQUIRE(e.field() == c.field);
      REQUIRE(std::string(e.what()).find('\n') == std::string::npos);
      if (!c.field.empty() && c.field != "name" && std::string_view(c.what) != "no size")
        REQUIRE(e.line() > 0);
    }
  }
  // A peel and a pop-up of one object, one of them named: accepted.
  const DigitiserTemplate ok =
      parseTemplate(size + peel +
                        "[[popup]]\nobject = \"linen\"\nname = \"linen up\"\ncentre = [80, 50]\n"
                        "radius_mm = 5\n",
                    "ok.toml");
  REQUIRE(ok.icons.size() == 2);
  REQUIRE(ok.find("linen up")->kind == IconKind::Popup);
}
