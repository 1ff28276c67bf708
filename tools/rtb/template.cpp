#include <filesystem>

#include <figures/template_sheet.h>
#include <fmt/format.h>
#include <rtb/json.h>
#include <rtb/outputs.h>
#include <rtb/template.h>

#include <projection/errors.h>
#include <projection/site.h>

namespace rtb {

nlohmann::ordered_json templateJson(const scene::DigitiserTemplate& tpl) {
  using scene::IconKind;
  nlohmann::ordered_json icons = nlohmann::ordered_json::array();
  for (const scene::TemplateIcon& i : tpl.icons) {
    nlohmann::ordered_json j;
    j["name"] = i.name;
    j["kind"] = std::string(scene::iconKindName(i.kind));
    if (i.object)
      j["object"] = std::string(scene::phantomObjects()[static_cast<size_t>(*i.object)].name);
    if (i.kind == IconKind::Peel || i.kind == IconKind::Lateral) {
      j["start"] = jsonVec(i.start);
      j["end"] = jsonVec(i.end);
    }
    if (i.kind == IconKind::Peel || i.kind == IconKind::Lateral || i.kind == IconKind::Turntable)
      j["capture_mm"] = i.captureMm;
    if (i.kind == IconKind::Turntable || i.kind == IconKind::Viewpoint ||
        i.kind == IconKind::Popup) {
      j["centre"] = jsonVec(i.centre);
      j["radius_mm"] = i.radiusMm;
    }
    if (i.kind == IconKind::Viewpoint) {
      j["theatre_centre"] = jsonVec(i.theatreCentre);
      j["sheet_up"] = jsonVec(i.sheetUp);
      j["metres_per_mm"] = i.metresPerMm;
      nlohmann::ordered_json rings = nlohmann::ordered_json::array();
      for (const scene::GalleryRing& r : i.rings)
        rings.push_back({{"name", r.name},
                         {"inner_mm", r.innerM / i.metresPerMm},
                         {"outer_mm", r.outerM / i.metresPerMm},
                         {"inner_m", r.innerM},
                         {"outer_m", r.outerM},
                         {"eye_height_m", r.eyeHeightM}});
      j["rings"] = rings;
    }
    icons.push_back(j);
  }
  nlohmann::ordered_json j;
  j["template"] = tpl.file;
  j["title"] = tpl.title;
  j["size_mm"] = jsonVec(tpl.sizeMm);
  j["icons"] = icons;
  return j;
}

std::string runTemplate(const TemplateRequest& r) {
  namespace fs = std::filesystem;
  // Everything checked before anything is drawn.
  std::optional<figures::Format> format;
  if (!r.out.empty()) {
    format = figures::formatOf(r.out);
    if (!format)
      throw projection::InputError(r.out, 0, "--out",
                                   "expected a file name ending in .pdf, .svg or .png");
    if (fs::is_directory(r.out))
      throw projection::InputError(r.out, 0, "--out", "is a directory, not a file name");
  }
  if (!(r.dpi >= 10 && r.dpi <= 1200))
    throw projection::InputError("<command line>", 0, "--dpi",
                                 fmt::format("must be within [10, 1200] (got {:g})", r.dpi));
  const scene::DigitiserTemplate tpl =
      r.templateFile.empty() ? scene::defaultTemplate() : scene::loadTemplate(r.templateFile);
  const projection::Site site =
      r.site.empty() ? projection::defaultSite() : projection::loadSite(r.site);
  std::string summary;
  if (format) {
    const fs::path out(r.out);
    Outputs outputs(out.has_parent_path() ? out.parent_path() : fs::path("."));
    figures::drawTemplate(tpl, outputs.temp(out.filename().string()), *format, r.dpi,
                          figures::tableOf(site.viewing));
    outputs.commit();
    summary = fmt::format("rtb template: {} icons on {:g} x {:g} mm -> {}", tpl.icons.size(),
                          tpl.sizeMm.x, tpl.sizeMm.y, r.out);
  }
  if (r.json)
    return templateJson(tpl).dump(2);
  if (summary.empty())
    summary = fmt::format("rtb template: {} icons on {:g} x {:g} mm (nothing drawn: give --out)",
                          tpl.icons.size(), tpl.sizeMm.x, tpl.sizeMm.y);
  return summary;
}

} // namespace rtb
