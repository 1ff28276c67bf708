// The digitiser template and the interpretation of pen strokes (paper section 3.3): what
// a visitor's pen on the printed sheet does to the model. No window here: every function
// is a pure function of the template, the state and the pen samples, so that the
// installation's window (installation/), a script and the tests feed the same path.
//
// Template files (TOML, templates/; millimetres on the sheet, origin bottom-left, y up):
//
//   title = "..."                     # optional, printed on the sheet
//   size_mm = [297.0, 210.0]
//   [[peel]]                          # one per peelable object
//   object = "linen"                  # a phantom object
//   name = "..."                      # optional; default the object's name
//   start = [40.0, 35.0]              # the central line: the feet end ...
//   end = [40.0, 175.0]               # ... and the head end
//   capture_mm = 12.0                 # how far beside the line a stroke still counts
//   [lateral]                         # optional: the plane shared by linen and skin
//   start = [...], end = [...], capture_mm = ...   # start: the body's -x side
//   [turntable]                       # optional
//   centre = [...], radius_mm = 20.0, capture_mm = 10.0
//   [gallery]                         # optional: the bird's-eye map of the balconies
//   centre = [...]                    # the theatre's centre on the sheet
//   theatre_centre = [0.0, 0.0]       # ... in the site frame (x, y, metres; z is up)
//   sheet_up = [0.0, 1.0]             # the site direction (x, y) the sheet's up shows
//   metres_per_mm = 0.075             # the map's scale
//   [[gallery.ring]]                  # one or more, from the inside out
//   name = "first gallery"            # optional
//   inner_m = 1.4, outer_m = 1.9, eye_height_m = 2.3   # in the theatre; eye z in the site
//   [[popup]]                         # one per object that pops up
//   object = "chest", centre = [...], radius_mm = 12.0
//
// Every icon lies on the sheet; bad values are projection::InputErrors naming the file,
// the line and the field.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include <projection/toml_fields.h>
#include <scene/phantom.h>

namespace scene {

enum class IconKind { Peel, Lateral, Turntable, Viewpoint, Popup };
std::string_view iconKindName(IconKind kind); // "peel", "lateral", ... (as rtb template --json)

struct GalleryRing {
  std::string name;
  double innerM = 0, outerM = 0; // distance from the theatre's centre, metres
  double eyeHeightM = 0;         // the eye's z in the site frame
};

struct TemplateIcon {
  std::string name;
  IconKind kind = IconKind::Peel;
  std::optional<PhantomObject> object; // Peel, Popup
  glm::dvec2 start{0.0}, end{0.0};     // Peel, Lateral: the central line (mm)
  double captureMm = 0;                // Peel, Lateral, Turntable
  glm::dvec2 centre{0.0};              // Turntable, Viewpoint, Popup (mm)
  double radiusMm = 0;                 // Turntable, Popup; Viewpoint: its outer ring's
  // Viewpoint only.
  glm::dvec2 theatreCentre{0.0};
  glm::dvec2 sheetUp{0.0, 1.0}; // unit
  double metresPerMm = 0;
  std::vector<GalleryRing> rings; // from the inside out, not overlapping
};

// Bounds of a template (docs/conventions.md, "Bounds").
inline constexpr double kMaxSheetMm = 2000.0;
inline constexpr size_t kMaxGalleryRings = 64;

struct DigitiserTemplate {
  std::string file; // where it was read from
  std::string title;
  glm::dvec2 sizeMm{0.0};
  std::vector<TemplateIcon> icons; // peel icons, lateral, turntable, gallery, pop-ups
  projection::FieldLines lines;

  const TemplateIcon* find(IconKind kind) const;    // the first of the kind, or nullptr
  const TemplateIcon* find(std::string_view) const; // by name, or nullptr
};

DigitiserTemplate parseTemplate(std::string_view text, const std::string& file);
DigitiserTemplate loadTemplate(const std::string& path);
// The template shipped with the project (templates/gustavianum.toml, built in).
DigitiserTemplate defaultTemplate();

// ---- interpretation: pure functions ----

// The pen's position projected onto the line start -> end, as a fraction clamped to
// [0, 1] (0 at the start).
double fractionAlong(glm::dvec2 start, glm::dvec2 end, glm::dvec2 p);
// Distance from p to the segment start -> end.
double distanceToSegment(glm::dvec2 start, glm::dvec2 end, glm::dvec2 p);
// The angle from the sheet's up direction to the line from `centre` to `p`, counter-
// clockwise positive, degrees in (-180, 180]; nullopt within 0.5 mm of the centre.
std::optional<double> turntableAngle(glm::dvec2 centre, glm::dvec2 p);
// The eye a hit in the gallery icon gives: the angle and distance from the theatre's
// centre (the sheet's up along sheet_up), at the height of the ring hit; nullopt outside
// every ring.
std::optional<glm::dvec3> galleryEye(const TemplateIcon& gallery, glm::dvec2 p);
// How far p is from an icon's target (0 inside a pop-up circle or the gallery's outer
// ring); the icon captures p when this is within its capture distance (pop-ups and the
// gallery: 0).
double iconDistance(const TemplateIcon& icon, glm::dvec2 p);
// The icon a pen put down at p captures: the nearest that captures it (the first in the
// template's order on a tie), or nullopt.
std::optional<size_t> iconAt(const DigitiserTemplate& tpl, glm::dvec2 p);

// One sample of the pen, in template millimetres.
struct PenSample {
  double t = 0; // seconds since the start
  glm::dvec2 mm{0.0};
  bool down = false;
};

// How long a pop-up takes to come out (and to go back), seconds.
inline constexpr double kPopupSeconds = 1.2;

// What the installation shows, as the strokes have made it.
struct InteractionState {
  PhantomPose pose;    // peel fractions, lateral plane, turntable, pop-up and its t
  glm::dvec3 eye{0.0}; // the viewer (site frame, metres)
  // The pop-up wanted out (nullopt: all in). The animation (advance) brings pose.popup
  // back to 0 before the next one comes out.
  std::optional<PhantomObject> popupWanted;
  std::optional<size_t> stroke; // the icon the pen holds while down
  bool penDown = false;
};

// What one sample changed.
struct PenEffect {
  enum : uint32_t { Peel = 1, Lateral = 2, Turntable = 4, Eye = 8, Popup = 16 };
  uint32_t changed = 0;
  std::optional<PhantomObject> peeled; // the object whose peel plane moved
  bool planeMoved() const { return (changed & (Peel | Lateral)) != 0; }
};

// Applies one pen sample. Pen down: the icon under the pen (iconAt) takes the stroke and
// keeps it until the pen is lifted, so that a stroke that wanders off its line still
// counts. While held: peel and lateral icons set their fraction (fractionAlong), the
// turntable its angle, the gallery the eye (inside a ring); a pop-up circle toggles its
// object only where the pen comes down (a second hit sends it back). A pen up releases.
PenEffect applyPen(const DigitiserTemplate& tpl, InteractionState& state, const PenSample& pen);

// Moves the pop-up animation on by dt seconds (kPopupSeconds each way); true when it moved.
bool advance(InteractionState& state, double dt);

} // namespace scene
