#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <rtb/json.h>
#include <rtb/keystone.h>
#include <rtb/outputs.h>

#include <projection/errors.h>
#include <projection/keystone.h>
#include <projection/landing.h>
#include <projection/matrix_file.h>
#include <projection/site.h>
#include <reference/image.h>
#include <scene/frame.h>
#include <scene/heatmap.h>
#include <scene/image_io.h>
#include <scene/scene_file.h>
#include <scene/virtual_projector.h>

namespace rtb {
namespace {

using projection::dmat4;
using projection::dvec2;
using projection::dvec3;
using projection::dvec4;

std::string mm(double x) {
  return std::isfinite(x) ? fmt::format("{:.3f}", x) : "inf";
}

struct Candidate {
  std::string name;
  std::optional<dmat4> K;
  std::string unusable; // why there is no matrix
};

// What the sections of the report share.
struct Context {
  const projection::Site& site;
  const projection::Viewing& v;
  const projection::ProjectorModel& p;
  glm::ivec2 res; // the projector's
  int winW, winH; // the image of the window
  Outputs& out;
};

// A part of the report: its JSON and its lines for the terminal.
struct Section {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  std::string lines;
  bool checkedOk = false; // the landing section: the checked matrix lands within the bounds
};

// The matrices to measure: every mode's (the site's own with its z row, the others with
// their default rows; unusable ones say why), and the user's matrix file. `checked` is
// the name of the one the verdict is about.
std::vector<Candidate> candidatesOf(const KeystoneRequest& req,
                                    const projection::SiteProjection& sp, std::string& checked) {
  const projection::Viewing& v = sp.viewing;
  const projection::ProjectorModel& p = *sp.projector;
  std::vector<Candidate> candidates;
  for (projection::KeystoneMode mode :
       {projection::KeystoneMode::None, projection::KeystoneMode::PaperPrinted,
        projection::KeystoneMode::Paper, projection::KeystoneMode::Exact}) {
    Candidate c{std::string(projection::toString(mode)), std::nullopt, ""};
    try {
      // The site's own mode with its own z row; the others with their default rows.
      c.K = mode == sp.keystone.mode
                ? sp.keystone.matrix
                : projection::computeKeystone(mode, std::nullopt, v, &p).matrix;
    } catch (const projection::SetupError& e) {
      c.unusable = e.what();
    }
    candidates.push_back(c);
    // The printed matrix's two faults apart: each fixed alone (docs/projection.md, 3.1-3.2).
    if (mode == projection::KeystoneMode::PaperPrinted)
      for (const auto& [name, make] :
           {std::pair{"printed-scaled", &projection::paperPrintedScaled},
            std::pair{"paper-unscaled", &projection::paperCorrectedUnscaled}}) {
        Candidate f{name, std::nullopt, ""};
        try {
          const dmat4 K = make(projection::paperParameters(v, p));
          projection::analyseKeystone(K, v, "matrix");
          f.K = K;
        } catch (const projection::SetupError& e) {
          f.unusable = e.what();
        }
        candidates.push_back(f);
      }
  }
  checked = std::string(projection::toString(sp.keystone.mode));
  if (!req.matrix.empty()) {
    const dmat4 K = projection::loadMatrixFile(req.matrix);
    try {
      projection::analyseKeystone(K, v, "matrix");
    } catch (const projection::SetupError& e) {
      throw projection::InputError(req.matrix, 0, e.field(), e.reason());
    }
    candidates.push_back({"matrix", K, ""});
    checked = "matrix";
  }

  return candidates;
}

// Where each matrix lands the window (the landing error over a grid, and the dot pattern
// drawn by our rasteriser, thrown by the projector and found again on the table).
Section landingByMode(const Context& ctx, const std::vector<Candidate>& candidates,
                      const std::string& checkedName, const scene::PatternMesh& pattern,
                      const scene::GrayImage& undistorted) {
  const auto& [site, v, p, res, winW, winH, out] = ctx;
  (void)site;
  nlohmann::ordered_json modes = nlohmann::ordered_json::object();
  std::string lines;
  bool checkedOk = false;
  std::string worstLine;
  for (const Candidate& c : candidates) {
    nlohmann::ordered_json m;
    if (!c.K) {
      m["unusable"] = c.unusable;
      modes[c.name] = m;
      lines += fmt::format("  {:<14} unusable: {}\n", c.name, c.unusable);
      continue;
    }
    const projection::LandingReport land = projection::measureLanding(*c.K, v, p);
    const dmat4 drawK = projection::withZRow(*c.K, projection::ZRow::NearExact, v, "matrix");
    const dmat4 clipFromWorld = drawK * v.clipFromView * v.viewFromWorld;
    const scene::GrayImage frame = scene::renderFrame(pattern.mesh, clipFromWorld, res);
    const scene::GrayImage window = scene::simulateWindow(frame, v, p, winW, winH);
    const scene::PatternMeasure dots = scene::measurePattern(window, pattern, *c.K, v, p);
    double diffSum = 0.0;
    size_t diffOff = 0;
    for (size_t k = 0; k < window.values.size(); ++k) {
      const double e = std::abs(window.values[k] - undistorted.values[k]);
      diffSum += e;
      diffOff += e > 0.25;
    }
    const double diffMean = diffSum / static_cast<double>(window.values.size());
    const double diffFraction =
        static_cast<double>(diffOff) / static_cast<double>(window.values.size());
    const bool dotsOk = dots.missing == 0 && dots.maxMm <= projection::kLandingBoundMm &&
                        dots.maxPx <= projection::kLandingBoundPx;
    const bool ok = land.withinBound() && dotsOk;

    m["max_mm"] = jsonNumber(land.maxMm);
    m["mean_mm"] = jsonNumber(land.meanMm);
    m["max_px"] = jsonNumber(land.maxPx);
    m["mean_px"] = jsonNumber(land.meanPx);
    m["within_bound"] = ok;
    m["samples"] = land.samples;
    m["lost"] = land.lost;
    m["unlit"] = land.unlit;
    m["worst"] = {{"window_ndc", {land.worst.q.x, land.worst.q.y}},
                  {"point", {land.worst.target.x, land.worst.target.y, land.worst.target.z}},
                  {"error_mm", jsonNumber(land.worst.errorMm)},
                  {"error_px", jsonNumber(land.worst.errorPx)},
                  {"shown", land.worst.shown}};
    m["dots"] = {{"max_mm", dots.maxMm},
                 {"mean_mm", dots.meanMm},
                 {"max_px", dots.maxPx},
                 {"missing", dots.missing},
                 {"spacing_max_deviation_mm", dots.spacingMaxDeviationMm},
                 {"spacing_relative", dots.spacingRelative},
                 {"straightness_mm", dots.straightnessMm}};
    // The table image against the undistorted image of the window (values 0..1).
    m["image"] = {{"mean_difference", diffMean}, {"fraction_off", diffFraction}};
    m["files"] = {{"frame", "frame_" + c.name + ".png"},
                  {"window", "window_" + c.name + ".png"},
                  {"error_map", "landing_" + c.name + ".png"}};
    modes[c.name] = m;
    lines += fmt::format("  {:<14} {:>10} {:>10} {:>9} {:>9}   {:>10} {:>9} {:>9} {:>9}   "
                         "{:>7.2f}%{}\n",
                         c.name, mm(land.maxMm), mm(land.meanMm), mm(land.maxPx), mm(land.meanPx),
                         dots.missing == dots.dots.size() ? "-" : mm(dots.maxMm),
                         mm(dots.spacingMaxDeviationMm), mm(dots.straightnessMm), dots.missing,
                         100.0 * diffFraction, c.name == checkedName ? "   <- checked" : "");

    scene::writeRgba8(out.temp("frame_" + c.name + ".png"), frame.width, frame.height,
                      frame.toRgba8());
    scene::writeRgba8(out.temp("window_" + c.name + ".png"), window.width, window.height,
                      window.toRgba8());
    const double scale =
        std::max(projection::kLandingBoundMm, std::isfinite(land.maxMm) ? land.maxMm : 1e3);
    scene::writeRgba8(out.temp("landing_" + c.name + ".png"), winW, winH,
                      scene::landingErrorMap(*c.K, v, p, winW, winH, scale));
    if (c.name == checkedName) {
      checkedOk = ok;
      const projection::LandingPoint& w = land.worst;
      worstLine = fmt::format(
          "  worst point of {}: window NDC ({:+.3f}, {:+.3f}), world ({:.4f}, {:.4f}, {:.4f}) m: "
          "{} mm, {} projector px{}; dots: max {} mm, {} px, {} missing",
          c.name, w.q.x, w.q.y, w.target.x, w.target.y, w.target.z, mm(w.errorMm), mm(w.errorPx),
          w.shown ? "" : " (drawn off the projector's image)", mm(dots.maxMm), mm(dots.maxPx),
          dots.missing);
    }
  }

  Section section;
  section.json = modes;
  section.lines = lines + worstLine + "\n";
  section.checkedOk = checkedOk;
  return section;
}

// Depth under the checked matrix, for each z row (its x, y and w rows kept).
Section depthByZRow(const Context& ctx, const dmat4& K, const std::string& checkedName) {
  const auto& [site, v, p, res, winW, winH, out] = ctx;
  (void)site, (void)winW, (void)winH;
  Section section;
  nlohmann::ordered_json& depth = section.json;
  std::string& lines = section.lines;
  lines += fmt::format("  depth under {} ({}x{} projector pixels), per z row:\n"
                       "  {:<11} {:>13} {:>19} {:>29} {:>13} {:>9} {:>6} {:>8}\n",
                       checkedName, res.x, res.y, "z row", "w'/w", "effective near m",
                       "effective far m (unbounded)", "range used", "bits lost", "order", "clips");
  for (projection::ZRow z :
       {projection::ZRow::Paper, projection::ZRow::Normalised, projection::ZRow::NearExact}) {
    const std::string name(projection::toString(z));
    const dmat4 Kz = projection::withZRow(K, z, v, "matrix");
    const projection::DepthSweep sweep = projection::depthSweep(Kz, v, p);
    const bool ordering = sweep.orderingKept;
    const size_t clipping = sweep.clipping;
    nlohmann::ordered_json dz;
    dz["w_positive"] = sweep.nonPositive == 0;
    dz["ordering_kept"] = ordering;
    dz["clips_kept_geometry"] = clipping > 0;
    dz["pixels_clipping"] = clipping;
    auto span = [&](const projection::DepthSweep::Range& r) {
      return nlohmann::ordered_json{jsonNumber(r.lo), jsonNumber(r.hi)};
    };
    dz["g"] = span(sweep.gRange);
    dz["effective_near_m"] = span(sweep.nearRange);
    dz["effective_far_m"] = span(sweep.farRange); // the finite values; and where unbounded:
    const double unbounded = double(sweep.farUnbounded) / (double(res.x) * double(res.y));
    dz["effective_far_unbounded_fraction"] = unbounded;
    dz["range_used"] = span(sweep.rangeRange);
    dz["bits_lost"] = span(sweep.bitsRange);
    nlohmann::ordered_json files;
    for (const auto& [quantity, field, range] : {std::tuple{"w", &sweep.g, sweep.gRange},
                                                 {"near", &sweep.effectiveNear, sweep.nearRange},
                                                 {"far", &sweep.effectiveFar, sweep.farRange},
                                                 {"range", &sweep.rangeUsed, sweep.rangeRange},
                                                 {"bits", &sweep.bitsLost, sweep.bitsRange}}) {
      const std::string file = fmt::format("depth_{}_{}.png", name, quantity);
      scene::writeRgba8(out.temp(file), res.x, res.y,
                        scene::heatMap(*field, res.x, res.y, range.lo, range.hi));
      files[quantity] = file;
    }
    dz["files"] = files;
    depth[name] = dz;
    auto text = [](const projection::DepthSweep::Range& r, const char* spec) {
      return fmt::format(fmt::runtime(spec), r.lo, r.hi);
    };
    lines += fmt::format(
        "  {:<11} {:>13} {:>19} {:>29} {:>13} {:>9} {:>6} {:>8}\n", name,
        text(sweep.gRange, "{:.3f}..{:.3f}"), text(sweep.nearRange, "{:.4f}..{:.4f}"),
        unbounded == 1.0 ? std::string("unbounded (100 %)")
                         : fmt::format("{} ({:.1f} %)", text(sweep.farRange, "{:.2f}..{:.2f}"),
                                       100.0 * unbounded),
        text(sweep.rangeRange, "{:.3f}..{:.3f}"), fmt::format("{:.2f}", sweep.bitsRange.hi),
        ordering ? "kept" : "LOST", clipping ? fmt::format("{} px", clipping) : "none");
  }
  return section;
}

// What the eye sees: the default scene drawn with the checked matrix, thrown onto the
// table, against the scene drawn directly from the eye through the window; and from the
// viewer's other eye and from a second viewer, for whom the table image is wrong.
Section whatTheEyeSees(const Context& ctx, const dmat4& K) {
  const auto& [site, v, p, res, winW, winH, out] = ctx;
  Section section;
  std::string& lines = section.lines;
  const scene::Scene sc = scene::defaultScene();
  scene::FrameSpec shown = scene::describeFrame(sc, site, res.x, res.y);
  shown.site.keystone.matrix = K;
  shown.site.clipFromWorld = K * v.clipFromView * v.viewFromWorld;
  const reference::Image frame = reference::renderOurs(shown);
  const reference::Image table = reference::tableImage(frame, v, p, winW, winH);
  scene::writeRgba8(out.temp("eye_table.png"), winW, winH, table.rgba());
  lines += fmt::format("  what the eye sees (the default scene, {} triangles), table image vs a "
                       "direct rendering from the eye:\n",
                       shown.primitives());
  std::vector<dvec3> points; // the scene's vertices in the world
  for (const scene::FrameItem& it : shown.items)
    if (!it.background)
      for (const glm::vec3& pos : it.mesh->positions)
        points.push_back(dvec3(it.worldFromObject * projection::dvec4(dvec3(pos), 1.0)));
  nlohmann::ordered_json eyes = nlohmann::ordered_json::array();
  const struct {
    const char* name;
    double offset; // along the window's horizontal, metres
  } viewers[] = {{"eye", 0.0}, {"other_eye", 0.065}, {"second_viewer", 0.5}};
  for (const auto& viewer : viewers) {
    projection::Site s = site;
    s.viewing.eye += viewer.offset * v.h;
    s.keystone = projection::KeystoneMode::None;
    const scene::FrameSpec direct = scene::describeFrame(sc, s, winW, winH);
    const reference::Image img = reference::renderOurs(direct);
    const reference::ImageDifference diff = reference::difference(table, img);
    // Parallax: how far apart on the window the two eyes see the scene's points.
    const projection::Parallax par = projection::parallaxOnWindow(v, v.VP, s.viewing.eye, points);
    const std::string file = fmt::format("eye_{}_direct.png", viewer.name);
    const std::string diffFile = fmt::format("eye_{}_diff.png", viewer.name);
    scene::writeRgba8(out.temp(file), winW, winH, img.rgba());
    scene::writeRgba8(out.temp(diffFile), winW, winH, diff.map.rgba());
    eyes.push_back({{"viewer", viewer.name},
                    {"offset_m", viewer.offset},
                    {"mean_difference", diff.mean},
                    {"fraction_off", diff.fraction},
                    {"parallax_max_mm", par.maxMm},
                    {"parallax_mean_mm", par.meanMm},
                    {"files", {{"direct", file}, {"difference", diffFile}}}});
    lines += fmt::format("  {:<14} {:>5.3f} m aside: mean difference {:5.2f}/255, {:5.2f} % of "
                         "pixels off by > {}/255; parallax on the window max {:.1f} mm\n",
                         viewer.name, viewer.offset, diff.mean, 100.0 * diff.fraction,
                         reference::ImageDifference::kOff, par.maxMm);
  }
  section.json = {{"table", "eye_table.png"}, {"viewers", eyes}};
  return section;
}

} // namespace

KeystoneResult runKeystone(const KeystoneRequest& req) {
  const projection::Site site =
      req.site.empty() ? projection::defaultSite() : projection::loadSite(req.site);
  const projection::SiteProjection sp = projection::projectSite(site);
  if (!sp.projector)
    throw projection::InputError(site.file, 0, "projector",
                                 "rtb keystone needs a [projector] section");
  const projection::Viewing& v = sp.viewing;
  const projection::ProjectorModel& p = *sp.projector;
  KeystoneResult result;
  const std::vector<Candidate> candidates = candidatesOf(req, sp, result.checked);

  Outputs out(req.outDir);
  const glm::ivec2 res = p.parameters().resolution;
  // The image of the window: about the projector's width in pixels, neither side above
  // 2048 (nor below 16), the window's aspect.
  const double aspect = v.height / v.width;
  const int winW = std::clamp(
      static_cast<int>(std::min<double>(std::clamp(res.x, 256, 2048), 2048.0 / aspect)), 16, 2048);
  const int winH = std::clamp(static_cast<int>(std::lround(winW * aspect)), 16, 2048);
  const Context ctx{site, v, p, res, winW, winH, out};
  const scene::PatternMesh pattern = scene::dotPattern(v);
  // The undistorted image of the window: the pattern drawn from the eye, no keystone.
  const scene::GrayImage undistorted =
      scene::renderFrame(pattern.mesh, v.clipFromView * v.viewFromWorld, glm::ivec2(winW, winH));

  nlohmann::ordered_json report;
  report["site"] = site.file;
  report["checked"] = result.checked;
  report["bound"] = {{"mm", projection::kLandingBoundMm}, {"px", projection::kLandingBoundPx}};
  report["projector_resolution"] = {res.x, res.y};
  report["pattern"] = {
      {"columns", pattern.columns}, {"rows", pattern.rows}, {"radius_mm", 1e3 * pattern.radius}};
  std::string lines = fmt::format(
      "rtb keystone: {} (projector {}x{}, window {:.0f} x {:.0f} mm)\n"
      "  {:<14} {:>10} {:>10} {:>9} {:>9}   {:>10} {:>9} {:>9} {:>9}   {:>8}\n",
      site.file, res.x, res.y, 1e3 * v.width, 1e3 * v.height, "landing:", "max mm", "mean mm",
      "max px", "mean px", "dots: max", "spacing", "straight", "missing", "image");

  const Section landing = landingByMode(ctx, candidates, result.checked, pattern, undistorted);
  report["modes"] = landing.json;
  lines += landing.lines;
  const Candidate& checked =
      *std::find_if(candidates.begin(), candidates.end(),
                    [&](const Candidate& c) { return c.name == result.checked; });
  report["depth"] = nlohmann::ordered_json::object();
  if (checked.K) {
    const Section depth = depthByZRow(ctx, *checked.K, result.checked);
    report["depth"] = depth.json;
    lines += depth.lines;
    const Section eye = whatTheEyeSees(ctx, *checked.K);
    report["eye"] = eye.json;
    lines += eye.lines;
  }
  const bool checkedOk = landing.checkedOk;
  report["within_bound"] = checkedOk;
  {
    std::ofstream f(out.temp("keystone.json"));
    f << report.dump(2) << "\n";
  }
  out.commit();
  lines += fmt::format("rtb keystone: {}: {} lands {} 0.5 mm and 1/4 projector pixel; wrote {}",
                       checkedOk ? "pass" : "FAIL", result.checked,
                       checkedOk ? "within" : "outside", req.outDir);
  result.ok = checkedOk;
  result.report = report;
  result.summary = lines;
  return result;
}

} // namespace rtb
