#include <utility>

#include <fmt/format.h>

#include <projection/errors.h>
#include <projection/input.h>
#include <projection/landing.h>
#include <projection/site.h>
#include <projection/toml_fields.h>

namespace projection {

int Site::lineOf(std::string_view field) const {
  auto it = lines.find(field);
  if (it != lines.end())
    return it->second;
  // A derived field ("window.up" checked against the normal) falls back to its table.
  auto table = lines.find(field.substr(0, field.find('.')));
  return table != lines.end() ? table->second : 0;
}

SiteOverride parseSiteOverride(std::string_view argument) {
  const size_t eq = argument.find('=');
  const std::string key(argument.substr(0, eq));
  const size_t dot = key.find('.');
  if (eq == std::string_view::npos || dot == std::string::npos || dot == 0 ||
      dot + 1 == key.size() || key.find('.', dot + 1) != std::string::npos)
    throw InputError(
        "<command line>", 0, "--set",
        fmt::format("{}: expected TABLE.KEY=VALUE (viewer.eye=[0.3,-2,2.5])", quote(argument)));
  return {key, std::string(argument.substr(eq + 1))};
}

namespace {

// The overrides put into the file's tables, each value a TOML document of its own.
void applyOverrides(toml::table& root, std::span<const SiteOverride> overrides) {
  for (const SiteOverride& o : overrides) {
    const std::string source = "--set " + o.key;
    toml::table value;
    try {
      value = toml::parse("value = " + o.value, source);
    } catch (const toml::parse_error& e) {
      throw InputError("<command line>", 0, source,
                       fmt::format("{}: not a TOML value ({})", quote(o.value), e.description()));
    }
    if (value.size() != 1)
      throw InputError("<command line>", 0, source,
                       fmt::format("{}: expected one TOML value", quote(o.value)));
    const size_t dot = o.key.find('.');
    const std::string table = o.key.substr(0, dot), key = o.key.substr(dot + 1);
    if (table != "window" && table != "viewer" && table != "frustum" && table != "projector" &&
        table != "tracker")
      throw InputError("<command line>", 0, source,
                       "unknown table (expected window, viewer, frustum, projector, tracker)");
    toml::node* t = root.get(table);
    if (t == nullptr)
      t = &root.insert_or_assign(table, toml::table{}).first->second;
    if (!t->is_table())
      failAt("<command line>", *t, table, "must be a table");
    t->as_table()->insert_or_assign(key, std::move(*value.get("value"))); // its source kept
  }
}

} // namespace

Site parseSite(std::string_view text, const std::string& file,
               std::span<const SiteOverride> overrides) {
  Site site;
  site.file = file;
  toml::table root = parseToml(text, file);
  applyOverrides(root, overrides);
  for (auto&& [key, node] : root) {
    const std::string_view k = key.str();
    if (k != "window" && k != "viewer" && k != "frustum" && k != "projector" && k != "tracker")
      failAt(file, node, std::string(k),
             "unknown table (expected window, viewer, frustum, projector, tracker)");
    if (!node.is_table())
      failAt(file, node, std::string(k), "must be a table");
    site.lines[std::string(k)] = lineOfNode(node);
  }
  const TomlFields top(file, site.lines, root, "");

  TomlFields window(file, site.lines, *top.table("window", true), "window");
  window.allowOnly({"centre", "normal", "up", "width", "height"});
  site.viewing.window.centre = window.vec3("centre");
  site.viewing.window.normal = window.vec3("normal");
  site.viewing.window.up = window.vec3("up");
  site.viewing.window.width = window.number("width");
  site.viewing.window.height = window.number("height");

  TomlFields viewer(file, site.lines, *top.table("viewer", true), "viewer");
  viewer.allowOnly({"eye", "eye_separation"});
  site.viewing.eye = viewer.vec3("eye");
  site.eyeSeparation =
      viewer.numberIn("eye_separation", 0.0, kMaxEyeSeparation, kDefaultEyeSeparation);

  TomlFields frustum(file, site.lines, *top.table("frustum", true), "frustum");
  frustum.allowOnly({"far", "near"});
  site.viewing.farDistance = frustum.number("far");
  site.viewing.nearDistance = frustum.optionalNumber("near");

  if (const toml::table* pt = top.table("projector", false)) {
    TomlFields proj(file, site.lines, *pt, "projector");
    proj.allowOnly({"position", "look_at", "up_hint", "throw_ratio", "lens_shift", "resolution",
                    "keystone", "z_row"});
    Projector p;
    p.position = proj.vec3("position");
    p.lookAt = proj.vec3("look_at");
    p.upHint = proj.vec3("up_hint");
    p.throwRatio = proj.number("throw_ratio");
    p.lensShift = proj.optionalVec2("lens_shift").value_or(dvec2(0.0));
    p.resolution = proj.intPair("resolution", 1, kMaxResolution);
    site.projector = p;
    site.keystone = KeystoneMode::Exact;
    if (auto mode = proj.optionalString("keystone")) {
      auto parsed = parseKeystoneMode(*mode);
      if (!parsed)
        proj.fail(*pt->get("keystone"), "projector.keystone",
                  fmt::format("unknown mode \"{}\" (expected exact, paper, paper-printed or none)",
                              *mode));
      site.keystone = *parsed;
    }
    if (auto z = proj.optionalString("z_row")) {
      auto parsed = parseZRow(*z);
      if (!parsed)
        proj.fail(
            *pt->get("z_row"), "projector.z_row",
            fmt::format("unknown z row \"{}\" (expected paper, normalised or near-exact)", *z));
      site.zRow = *parsed;
    }
  }
  if (const toml::table* tt = top.table("tracker", false)) {
    TomlFields tr(file, site.lines, *tt, "tracker");
    tr.allowOnly({"origin", "x_axis", "y_axis", "unit_m"});
    TrackerMapping m;
    m.origin = tr.vec3("origin");
    const dvec3 x = tr.vec3("x_axis"), y = tr.vec3("y_axis");
    if (!(glm::length(x) > 0))
      tr.fail(*tt->get("x_axis"), "tracker.x_axis", "must not be zero");
    if (!(glm::length(y) > 0))
      tr.fail(*tt->get("y_axis"), "tracker.y_axis", "must not be zero");
    m.xAxis = glm::normalize(x);
    m.yAxis = glm::normalize(y);
    const double c = glm::dot(m.xAxis, m.yAxis);
    if (std::abs(c) > kMaxUpNormalCosine)
      tr.fail(*tt->get("y_axis"), "tracker.y_axis",
              fmt::format("must be perpendicular to x_axis (cos = {:.3g}, at most {:g})", c,
                          kMaxUpNormalCosine));
    if (tt->get("unit_m")) {
      m.unitMetres = tr.numberIn("unit_m", 0.0, 1e3, 0.01);
      if (!(m.unitMetres > 0))
        tr.fail(*tt->get("unit_m"), "tracker.unit_m", "must be above 0");
    }
    site.tracker = m;
  }
  return site;
}

std::array<dvec3, 2> stereoEyes(const Site& site) {
  const ViewingInput& v = site.viewing;
  const dvec3 gaze = v.window.centre - v.eye;
  dvec3 right = glm::cross(gaze, dvec3(0.0, 0.0, 1.0));
  if (glm::length(right) < 1e-9 * std::max(1.0, glm::length(gaze))) // looking straight down
    right = glm::cross(v.window.up, v.window.normal);
  right = glm::normalize(right);
  const dvec3 half = 0.5 * site.eyeSeparation * right;
  return {v.eye - half, v.eye + half};
}

Site loadSite(const std::string& path, std::span<const SiteOverride> overrides) {
  return parseSite(readTextFile(path, "site file"), path, overrides);
}

Site defaultSite(std::span<const SiteOverride> overrides) {
  return parseSite(defaultSiteText(), std::string(kDefaultSiteName), overrides);
}

double litFraction(const Viewing& v, const ProjectorModel& p) {
  int lit = 0;
  for (int j = 0; j < kLandingRows; ++j)
    for (int i = 0; i < kLandingColumns; ++i) {
      const dvec2 q(-1.0 + 2.0 * i / (kLandingColumns - 1), -1.0 + 2.0 * j / (kLandingRows - 1));
      lit += p.ndcLighting(v.windowPoint(q)).has_value();
    }
  return lit / double(kLandingColumns * kLandingRows);
}

SiteProjection projectSite(const Site& site) {
  SiteProjection sp{site, {}, std::nullopt, {}, dmat4(1.0)};
  try {
    sp.viewing = computeViewing(site.viewing);
    if (site.projector) {
      sp.projector.emplace(*site.projector);
      const double lit = litFraction(sp.viewing, *sp.projector);
      if (lit < kMinLitFraction)
        throw SetupError(
            "projector.look_at",
            fmt::format("the projector cannot light the table: its image covers {:.2g} "
                        "% of the window (at least {:g} % needed); aim it at the "
                        "window or use a shorter throw",
                        100.0 * lit, 100.0 * kMinLitFraction));
    }
    sp.keystone = computeKeystone(site.keystone, site.zRow, sp.viewing,
                                  sp.projector ? &*sp.projector : nullptr);
  } catch (const SetupError& e) {
    const int line = site.lineOf(e.field());
    if (line == kCommandLine)
      throw InputError("<command line>", 0, "--set " + e.field(), e.reason());
    throw InputError(site.file, line, e.field(), e.reason());
  }
  sp.clipFromWorld = sp.keystone.matrix * sp.viewing.clipFromView * sp.viewing.viewFromWorld;
  return sp;
}

} // namespace projection
