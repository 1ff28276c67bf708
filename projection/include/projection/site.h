// Site files: the measured physical set-up in TOML (sites/*.toml), and everything
// the projection library derives from it.
//
// Schema (metres, world frame, z up; every key below is the only spelling accepted,
// and an unknown key is an error):
//   [window]    centre, normal, up (3 numbers each), width, height (numbers > 0)
//   [viewer]    eye (3 numbers), eye_separation (optional, metres in [0, 0.5], default 0.065:
//               stereo's two eyes either side of eye)
//   [frustum]   far (> 0; glFrustum far = d + far), near (optional, explicit near distance)
//   [projector] optional: position, look_at, up_hint (3 numbers), throw_ratio (> 0),
//               resolution (2 integers), lens_shift (2 numbers, default [0, 0]),
//               keystone ("exact" | "paper" | "paper-printed" | "none", default "exact"),
//               z_row ("paper" | "normalised" | "near-exact", default by mode; an
//               extension of the schema in ARCHITECTURE.md)
//   [tracker]   optional: where a head tracker's positions lie in the site frame: origin
//               (3 numbers, metres), x_axis and y_axis (3 numbers each, perpendicular: the
//               tracker's axes in the site frame; z is x cross y), unit_m (> 0, metres per
//               tracker unit, default 0.01: OpenTrack sends centimetres)
// Numbers may be written as integers; they must be finite and at most kMaxMagnitude
// in absolute value. Without [projector] the keystone is "none".
#pragma once

#include <array>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <projection/keystone.h>
#include <projection/matrix.h>
#include <projection/projector.h>
#include <projection/toml_fields.h>
#include <projection/viewing.h>

namespace projection {

// Largest absolute value accepted for any number in a site file (10 km).
inline constexpr double kMaxMagnitude = 1e4;

// The map from a head tracker's frame into the site frame ([tracker]).
struct TrackerMapping {
  dvec3 origin{0.0};
  dvec3 xAxis{1.0, 0.0, 0.0}, yAxis{0.0, 1.0, 0.0}; // unit, perpendicular
  double unitMetres = 0.01;
  dvec3 toSite(const dvec3& p) const {
    return origin + unitMetres * (p.x * xAxis + p.y * yAxis + p.z * glm::cross(xAxis, yAxis));
  }
};

inline constexpr double kDefaultEyeSeparation = 0.065;
inline constexpr double kMaxEyeSeparation = 0.5;

struct Site {
  std::string file; // the path as given, or the name of the built-in default
  ViewingInput viewing;
  std::optional<Projector> projector;
  KeystoneMode keystone = KeystoneMode::None;
  std::optional<ZRow> zRow;
  double eyeSeparation = kDefaultEyeSeparation;
  std::optional<TrackerMapping> tracker;
  // Line of each field ("window.up") in the file, for error messages.
  FieldLines lines;

  int lineOf(std::string_view field) const;
};

// Stereo's two eyes (left, right): the site's eye moved by half the eye separation each way
// along the viewer's right, the horizontal direction across the gaze to the window centre
// (gaze x world up; the window's h where the gaze is vertical). Dual-piped, as the paper
// designed it: each eye's frustum through the same projector's keystone.
std::array<dvec3, 2> stereoEyes(const Site& site);

// A field of a site given on the command line (rtb explain --set viewer.eye=[0.3,-2,2.5]):
// TABLE.KEY and a TOML value, put in place of (or beside) the file's before the site is read,
// so that it gives exactly what editing the file gives. Errors in it name "--set TABLE.KEY".
struct SiteOverride {
  std::string key;   // "viewer.eye"
  std::string value; // "[0.3, -2, 2.5]", TOML
};
// "TABLE.KEY=VALUE"; InputError naming "--set" when it is not of that form.
SiteOverride parseSiteOverride(std::string_view argument);

// Parses and validates the form of a site (keys, types, ranges), with the overrides in
// place. `file` names the source in errors. Throws InputError.
Site parseSite(std::string_view text, const std::string& file,
               std::span<const SiteOverride> overrides = {});
// Reads and parses a site file. Throws InputError (also for a missing file).
Site loadSite(const std::string& path, std::span<const SiteOverride> overrides = {});

// The default site, sites/gustavianum.toml, built into the library.
inline constexpr std::string_view kDefaultSiteName = "sites/gustavianum.toml";
std::string_view defaultSiteText();
Site defaultSite(std::span<const SiteOverride> overrides = {});

// Everything derived from a site.
struct SiteProjection {
  Site site;
  Viewing viewing;
  std::optional<ProjectorModel> projector;
  Keystone keystone;
  dmat4 clipFromWorld{1.0}; // keystone * frustum * T
};

// Smallest fraction of the window a site's projector must light: a projector that lights
// less cannot show the image on the table, whatever the keystone mode.
inline constexpr double kMinLitFraction = 0.01;

// The fraction of the window's sample points that the projector's image lights, on the
// grid that rtb keystone measures landing errors on (kLandingColumns x kLandingRows of
// landing.h, edges included): an accepted site always has landing samples.
double litFraction(const Viewing& v, const ProjectorModel& p);

// Computes the viewing, projector and keystone of a site. A set-up that cannot work
// (d <= 0, up not perpendicular to normal, a projector looking away or lighting less
// than kMinLitFraction of the window, ...) throws InputError naming the file, the line
// and the field.
SiteProjection projectSite(const Site& site);

} // namespace projection
