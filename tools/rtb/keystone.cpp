#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <rtb/keystone.h>
#include <rtb/outputs.h>

#include <projection/errors.h>
#include <projection/keystone.h>
#include <projection/landing.h>
#include <projection/site.h>
#include <scene/image_io.h>
#include <scene/virtual_projector.h>

namespace rtb {
namespace {

using projection::dmat4;
using projection::dvec2;
using projection::dvec4;

projection::dmat4 readMatrix(const std::string& path) {
  auto fail = [&](const std::string& field, const std::string& why) {
    return projection::InputError(path, 0, field, why);
  };
  std::ifstream in(path);
  if (!in)
    throw fail("", "cannot open the matrix file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw fail("", fmt::format("not valid JSON (byte {})", e.byte));
  }
  if (!j.is_object() || !j.contains("matrix"))
    throw fail("matrix", "missing: expected {\"matrix\": [[4 numbers], [..], [..], [..]]}, rows");
  for (const auto& [key, value] : j.items())
    if (key != "matrix")
      throw fail(key, "unknown key (only \"matrix\" is read)");
  const nlohmann::json& m = j["matrix"];
  if (!m.is_array() || m.size() != 4)
    throw fail("matrix", "must be 4 rows of 4 numbers");
  dvec4 rows[4];
  for (int r = 0; r < 4; ++r) {
    const nlohmann::json& row = m[static_cast<size_t>(r)];
    if (!row.is_array() || row.size() != 4)
      throw fail(fmt::format("matrix[{}]", r), "must be a row of 4 numbers");
    for (int c = 0; c < 4; ++c) {
      const nlohmann::json& x = row[static_cast<size_t>(c)];
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        throw fail(fmt::format("matrix[{}][{}]", r, c), "must be a finite number");
      rows[r][c] = x.get<double>();
    }
  }
  return projection::mat4FromRows(rows[0], rows[1], rows[2], rows[3]);
}

// A heat map of the landing error over the window, scaled to `scale` mm (top row first).
std::vector<uint8_t> errorMap(const dmat4& K, const projection::Viewing& v,
                              const projection::ProjectorModel& p, int width, int height,
                              double scale) {
  std::vector<uint8_t> rgba(static_cast<size_t>(width) * height * 4, 0);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const dvec2 q(-1.0 + 2.0 * (i + 0.5) / width, -1.0 + 2.0 * (j + 0.5) / height);
      uint8_t* px = &rgba[(static_cast<size_t>(height - 1 - j) * width + i) * 4];
      px[3] = 255;
      const auto through = p.ndcThrough(v.windowPoint(q));
      if (!through || std::abs(through->x) > 1.0 || std::abs(through->y) > 1.0)
        continue; // unlit: black
      const projection::LandingPoint l = projection::landingOf(K, v, p, q);
      if (!l.shown) { // drawn off the projector's image: magenta
        px[0] = 255;
        px[2] = 255;
        continue;
      }
      // Dark blue (0) -> cyan -> yellow -> red (scale and above).
      const double t = std::clamp(l.errorMm / scale, 0.0, 1.0);
      const double r = std::clamp(3.0 * t - 1.0, 0.0, 1.0);
      const double g = t < 2.0 / 3.0 ? std::clamp(3.0 * t, 0.0, 1.0) : 3.0 * (1.0 - t);
      const double b = std::clamp(1.0 - 1.5 * t, 0.0, 1.0) * 0.8 + 0.2 * (1.0 - t);
      px[0] = static_cast<uint8_t>(std::lround(255 * r));
      px[1] = static_cast<uint8_t>(std::lround(255 * g));
      px[2] = static_cast<uint8_t>(std::lround(255 * b));
    }
  return rgba;
}

nlohmann::json number(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

std::string mm(double x) {
  return std::isfinite(x) ? fmt::format("{:.3f}", x) : "inf";
}

struct Candidate {
  std::string name;
  std::optional<dmat4> K;
  std::string unusable; // why there is no matrix
};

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
  }
  KeystoneResult result;
  result.checked = std::string(projection::toString(sp.keystone.mode));
  if (!req.matrix.empty()) {
    const dmat4 K = readMatrix(req.matrix);
    try {
      projection::analyseKeystone(K, v, "matrix");
    } catch (const projection::SetupError& e) {
      throw projection::InputError(req.matrix, 0, e.field(), e.reason());
    }
    candidates.push_back({"matrix", K, ""});
    result.checked = "matrix";
  }

  makeOutputDirectory(req.outDir);
  Outputs out(req.outDir);
  const glm::ivec2 res = p.parameters().resolution;
  const int winW = std::clamp(res.x, 256, 2048);
  const int winH = std::max(1, static_cast<int>(std::lround(winW * v.height / v.width)));
  const scene::PatternMesh pattern = scene::dotPattern(v);

  nlohmann::ordered_json report;
  report["site"] = site.file;
  report["checked"] = result.checked;
  report["bound"] = {{"mm", projection::kLandingBoundMm}, {"px", projection::kLandingBoundPx}};
  report["projector_resolution"] = {res.x, res.y};
  report["pattern"] = {
      {"columns", pattern.columns}, {"rows", pattern.rows}, {"radius_mm", 1e3 * pattern.radius}};
  nlohmann::ordered_json modes = nlohmann::ordered_json::object();
  std::string lines =
      fmt::format("rtb keystone: {} (projector {}x{}, window {:.0f} x {:.0f} mm)\n"
                  "  {:<14} {:>10} {:>10} {:>9}   {:>10} {:>9} {:>9} {:>9}\n",
                  site.file, res.x, res.y, 1e3 * v.width, 1e3 * v.height, "landing:", "max mm",
                  "mean mm", "max px", "dots: max", "spacing", "straight", "missing");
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
    const dmat4 drawK = projection::withNearExactZRow(*c.K, v, "matrix");
    const dmat4 clipFromWorld = drawK * v.clipFromView * v.viewFromWorld;
    const scene::GrayImage frame = scene::renderFrame(pattern.mesh, clipFromWorld, res);
    const scene::GrayImage window = scene::simulateWindow(frame, v, p, winW, winH);
    const scene::PatternMeasure dots = scene::measurePattern(window, pattern, *c.K, v, p);
    const bool dotsOk = dots.missing == 0 && dots.maxMm <= projection::kLandingBoundMm &&
                        dots.maxPx <= projection::kLandingBoundPx;
    const bool ok = land.withinBound() && dotsOk;

    m["max_mm"] = number(land.maxMm);
    m["mean_mm"] = number(land.meanMm);
    m["max_px"] = number(land.maxPx);
    m["mean_px"] = number(land.meanPx);
    m["within_bound"] = ok;
    m["samples"] = land.samples;
    m["lost"] = land.lost;
    m["unlit"] = land.unlit;
    m["worst"] = {{"window_ndc", {land.worst.q.x, land.worst.q.y}},
                  {"point", {land.worst.target.x, land.worst.target.y, land.worst.target.z}},
                  {"error_mm", number(land.worst.errorMm)},
                  {"error_px", number(land.worst.errorPx)},
                  {"shown", land.worst.shown}};
    m["dots"] = {{"max_mm", dots.maxMm},
                 {"mean_mm", dots.meanMm},
                 {"max_px", dots.maxPx},
                 {"missing", dots.missing},
                 {"spacing_max_deviation_mm", dots.spacingMaxDeviationMm},
                 {"spacing_relative", dots.spacingRelative},
                 {"straightness_mm", dots.straightnessMm}};
    m["files"] = {{"frame", "frame_" + c.name + ".png"},
                  {"window", "window_" + c.name + ".png"},
                  {"error_map", "landing_" + c.name + ".png"}};
    modes[c.name] = m;
    lines += fmt::format("  {:<14} {:>10} {:>10} {:>9}   {:>10} {:>9} {:>9} {:>9}{}\n", c.name,
                         mm(land.maxMm), mm(land.meanMm), mm(land.maxPx),
                         dots.missing == dots.dots.size() ? "-" : mm(dots.maxMm),
                         mm(dots.spacingMaxDeviationMm), mm(dots.straightnessMm), dots.missing,
                         c.name == result.checked ? "   <- checked" : "");

    scene::writeRgba8(out.temp("frame_" + c.name + ".png"), frame.width, frame.height,
                      frame.toRgba8());
    scene::writeRgba8(out.temp("window_" + c.name + ".png"), window.width, window.height,
                      window.toRgba8());
    const double scale =
        std::max(projection::kLandingBoundMm, std::isfinite(land.maxMm) ? land.maxMm : 1e3);
    scene::writeRgba8(out.temp("landing_" + c.name + ".png"), winW, winH,
                      errorMap(*c.K, v, p, winW, winH, scale));
    if (c.name == result.checked) {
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
  report["modes"] = modes;
  report["within_bound"] = checkedOk;
  {
    std::ofstream f(out.temp("keystone.json"));
    f << report.dump(2) << "\n";
  }
  out.commit();
  lines += worstLine + "\n";
  lines += fmt::format("rtb keystone: {}: {} lands {} 0.5 mm and 1/4 projector pixel; wrote {}",
                       checkedOk ? "pass" : "FAIL", result.checked,
                       checkedOk ? "within" : "outside", req.outDir);
  result.ok = checkedOk;
  result.report = report;
  result.summary = lines;
  return result;
}

} // namespace rtb
