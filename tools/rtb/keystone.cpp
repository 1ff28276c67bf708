#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <rtb/keystone.h>
#include <rtb/outputs.h>

#include <projection/errors.h>
#include <projection/keystone.h>
#include <projection/landing.h>
#include <projection/matrix_file.h>
#include <projection/site.h>
#include <reference/image.h>
#include <scene/frame.h>
#include <scene/image_io.h>
#include <scene/scene_file.h>
#include <scene/virtual_projector.h>

namespace rtb {
namespace {

using projection::dmat4;
using projection::dvec2;
using projection::dvec3;
using projection::dvec4;

// Dark blue (0) -> cyan -> yellow -> red (1).
void ramp(double t, uint8_t* px) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = std::clamp(3.0 * t - 1.0, 0.0, 1.0);
  const double g = t < 2.0 / 3.0 ? std::clamp(3.0 * t, 0.0, 1.0) : 3.0 * (1.0 - t);
  const double b = std::clamp(1.0 - 1.5 * t, 0.0, 1.0) * 0.8 + 0.2 * (1.0 - t);
  px[0] = static_cast<uint8_t>(std::lround(255 * r));
  px[1] = static_cast<uint8_t>(std::lround(255 * g));
  px[2] = static_cast<uint8_t>(std::lround(255 * b));
  px[3] = 255;
}

// A heat map of the landing error over the window, scaled to `scale` mm (top row first):
// black where the projector cannot reach, magenta where K draws off its image.
std::vector<uint8_t> errorMap(const dmat4& K, const projection::Viewing& v,
                              const projection::ProjectorModel& p, int width, int height,
                              double scale) {
  std::vector<uint8_t> rgba(static_cast<size_t>(width) * height * 4, 0);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const dvec2 q(-1.0 + 2.0 * (i + 0.5) / width, -1.0 + 2.0 * (j + 0.5) / height);
      uint8_t* px = &rgba[(static_cast<size_t>(height - 1 - j) * width + i) * 4];
      px[3] = 255;
      if (!p.ndcLighting(v.windowPoint(q)))
        continue;
      const projection::LandingPoint l = projection::landingOf(K, v, p, q);
      if (!l.shown) {
        px[0] = 255;
        px[2] = 255;
        continue;
      }
      ramp(l.errorMm / scale, px);
    }
  return rgba;
}

// A scalar field over the projector's pixels, as a heat map from its min to its max.
struct Field {
  int width = 0, height = 0;
  std::vector<double> values; // rows bottom-up
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  void set(int i, int j, double x) {
    values[static_cast<size_t>(j) * width + i] = x;
    if (std::isfinite(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  std::vector<uint8_t> heatMap() const {
    std::vector<uint8_t> rgba(static_cast<size_t>(width) * height * 4, 0);
    for (int j = 0; j < height; ++j)
      for (int i = 0; i < width; ++i) {
        const double x = values[static_cast<size_t>(j) * width + i];
        uint8_t* px = &rgba[(static_cast<size_t>(height - 1 - j) * width + i) * 4];
        px[3] = 255;
        // A field constant up to rounding is drawn in one colour.
        const bool constant = !(hi - lo > 1e-9 * std::max(1.0, std::abs(hi)));
        if (std::isfinite(x))
          ramp(constant ? 0.0 : (x - lo) / (hi - lo), px);
        else
          px[0] = px[1] = px[2] = 255; // no limit on that side: white
      }
    return rgba;
  }
};

// The projector frame thrown onto the window, sampled at the centres of a width x height
// grid over the window (scene::simulateWindow, channel by channel): what a camera at the
// eye sees of the table (window NDC is what the eye sees, the orthoscopic property).
reference::Image tableImage(const reference::Image& frame, const projection::Viewing& v,
                            const projection::ProjectorModel& p, int width, int height) {
  scene::GrayImage channel[3];
  for (int c = 0; c < 3; ++c) {
    channel[c].width = frame.width;
    channel[c].height = frame.height;
    channel[c].values.resize(frame.color.size());
    for (size_t k = 0; k < frame.color.size(); ++k)
      channel[c].values[k] = static_cast<float>((frame.color[k] >> (8 * c)) & 0xFF) / 255.0f;
    channel[c] = scene::simulateWindow(channel[c], v, p, width, height);
  }
  reference::Image out(width, height);
  auto byte = [](float x) {
    return static_cast<uint8_t>(std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f));
  };
  for (size_t k = 0; k < out.color.size(); ++k)
    out.color[k] = raster::packRgba8(byte(channel[0].values[k]), byte(channel[1].values[k]),
                                     byte(channel[2].values[k]), 255);
  return out;
}

struct ImageDifference {
  double mean = 0.0;     // mean absolute difference per channel, 0..255
  double fraction = 0.0; // pixels where a channel differs by more than kOff
  reference::Image map;  // the difference, brightened 4 x
};
constexpr int kOff = 24;

ImageDifference difference(const reference::Image& a, const reference::Image& b) {
  ImageDifference d;
  d.map = reference::Image(a.width, a.height);
  double sum = 0.0;
  size_t off = 0;
  for (size_t k = 0; k < a.color.size(); ++k) {
    int worst = 0;
    uint8_t ch[3];
    for (int c = 0; c < 3; ++c) {
      const int x = static_cast<int>((a.color[k] >> (8 * c)) & 0xFF);
      const int y = static_cast<int>((b.color[k] >> (8 * c)) & 0xFF);
      sum += std::abs(x - y);
      worst = std::max(worst, std::abs(x - y));
      ch[c] = static_cast<uint8_t>(std::min(255, 4 * std::abs(x - y)));
    }
    off += worst > kOff;
    d.map.color[k] = raster::packRgba8(ch[0], ch[1], ch[2], 255);
  }
  d.mean = sum / (3.0 * static_cast<double>(a.color.size()));
  d.fraction = static_cast<double>(off) / static_cast<double>(a.color.size());
  return d;
}

// Where the eye at `eye` sees world point x on the window plane.
dvec3 seenOnWindow(const projection::Viewing& v, const dvec3& eye, const dvec3& x) {
  const double t = glm::dot(v.C - eye, v.n) / glm::dot(x - eye, v.n);
  return eye + (x - eye) * t;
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
    const dmat4 K = projection::loadMatrixFile(req.matrix);
    try {
      projection::analyseKeystone(K, v, "matrix");
    } catch (const projection::SetupError& e) {
      throw projection::InputError(req.matrix, 0, e.field(), e.reason());
    }
    candidates.push_back({"matrix", K, ""});
    result.checked = "matrix";
  }

  Outputs out(req.outDir);
  const glm::ivec2 res = p.parameters().resolution;
  // The image of the window: about the projector's width in pixels, neither side above
  // 2048 (nor below 16), the window's aspect.
  const double aspect = v.height / v.width;
  const int winW = std::clamp(
      static_cast<int>(std::min<double>(std::clamp(res.x, 256, 2048), 2048.0 / aspect)), 16, 2048);
  const int winH = std::clamp(static_cast<int>(std::lround(winW * aspect)), 16, 2048);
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
  nlohmann::ordered_json modes = nlohmann::ordered_json::object();
  std::string lines = fmt::format(
      "rtb keystone: {} (projector {}x{}, window {:.0f} x {:.0f} mm)\n"
      "  {:<14} {:>10} {:>10} {:>9} {:>9}   {:>10} {:>9} {:>9} {:>9}   {:>8}\n",
      site.file, res.x, res.y, 1e3 * v.width, 1e3 * v.height, "landing:", "max mm", "mean mm",
      "max px", "mean px", "dots: max", "spacing", "straight", "missing", "image");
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
                         100.0 * diffFraction, c.name == result.checked ? "   <- checked" : "");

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
  lines += worstLine + "\n";

  // Depth under the checked matrix, for each z row (its x, y and w rows kept).
  const Candidate& checked =
      *std::find_if(candidates.begin(), candidates.end(),
                    [&](const Candidate& c) { return c.name == result.checked; });
  nlohmann::ordered_json depth = nlohmann::ordered_json::object();
  if (checked.K) {
    lines += fmt::format("  depth under {} ({}x{} projector pixels), per z row:\n"
                         "  {:<11} {:>13} {:>19} {:>17} {:>13} {:>9} {:>6} {:>8}\n",
                         result.checked, res.x, res.y, "z row", "w'/w", "effective near m",
                         "effective far m", "range used", "bits lost", "order", "clips");
    for (projection::ZRow z :
         {projection::ZRow::Paper, projection::ZRow::Normalised, projection::ZRow::NearExact}) {
      const std::string name(projection::toString(z));
      const dmat4 Kz = projection::withZRow(*checked.K, z, v, "matrix");
      Field g, en, ef, range, bits;
      for (Field* f : {&g, &en, &ef, &range, &bits}) {
        f->width = res.x;
        f->height = res.y;
        f->values.assign(static_cast<size_t>(res.x) * res.y, 0.0);
      }
      size_t nonPositive = 0, clipping = 0;
      for (int j = 0; j < res.y; ++j)
        for (int i = 0; i < res.x; ++i) {
          const auto a = projection::depthAt(Kz, v, p.pixelToNdc(dvec2(i + 0.5, j + 0.5)));
          if (!a) {
            ++nonPositive;
            continue;
          }
          g.set(i, j, a->g);
          en.set(i, j, a->effectiveNear);
          ef.set(i, j, a->effectiveFar);
          range.set(i, j, a->rangeUsed);
          bits.set(i, j, -std::log2(a->rangeUsed));
          clipping += a->clipsKept;
        }
      const bool ordering = projection::row(Kz, 2).z > 0.0 && nonPositive == 0;
      nlohmann::ordered_json dz;
      dz["w_positive"] = nonPositive == 0;
      dz["ordering_kept"] = ordering;
      dz["clips_kept_geometry"] = clipping > 0;
      dz["pixels_clipping"] = clipping;
      dz["g"] = {number(g.lo), number(g.hi)};
      dz["effective_near_m"] = {number(en.lo), number(en.hi)};
      dz["effective_far_m"] = {number(ef.lo), number(ef.hi)};
      dz["range_used"] = {number(range.lo), number(range.hi)};
      dz["bits_lost"] = {number(bits.lo), number(bits.hi)};
      nlohmann::ordered_json files;
      for (auto [quantity, field] :
           {std::pair{"w", &g}, {"near", &en}, {"far", &ef}, {"range", &range}, {"bits", &bits}}) {
        const std::string file = fmt::format("depth_{}_{}.png", name, quantity);
        scene::writeRgba8(out.temp(file), res.x, res.y, field->heatMap());
        files[quantity] = file;
      }
      dz["files"] = files;
      depth[name] = dz;
      auto span = [](const Field& f, const char* spec) {
        return fmt::format(fmt::runtime(spec), f.lo, f.hi);
      };
      lines += fmt::format("  {:<11} {:>13} {:>19} {:>17} {:>13} {:>9} {:>6} {:>8}\n", name,
                           span(g, "{:.3f}..{:.3f}"), span(en, "{:.4f}..{:.4f}"),
                           std::isfinite(ef.hi) ? span(ef, "{:.2f}..{:.2f}") : "inf",
                           span(range, "{:.3f}..{:.3f}"), fmt::format("{:.2f}", bits.hi),
                           ordering ? "kept" : "LOST",
                           clipping ? fmt::format("{} px", clipping) : "none");
    }
  }
  report["depth"] = depth;

  // What the eye sees: the default scene drawn with the checked matrix, thrown onto the
  // table, against the scene drawn directly from the eye through the window; and from
  // the viewer's other eye and from a second viewer, for whom the table image is wrong.
  if (checked.K) {
    const scene::Scene sc = scene::defaultScene();
    scene::FrameSpec shown = scene::describeFrame(sc, site, res.x, res.y);
    shown.site.keystone.matrix = *checked.K;
    shown.site.clipFromWorld = *checked.K * v.clipFromView * v.viewFromWorld;
    const reference::Image frame = reference::renderOurs(shown);
    const reference::Image table = tableImage(frame, v, p, winW, winH);
    scene::writeRgba8(out.temp("eye_table.png"), winW, winH, table.rgbaTopDown());
    lines += fmt::format("  what the eye sees (the default scene, {} triangles), table image vs a "
                         "direct rendering from the eye:\n",
                         shown.primitives());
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
      const ImageDifference diff = difference(table, img);
      // Parallax: how far apart on the window the two eyes see the scene's points.
      double pMax = 0.0, pSum = 0.0;
      size_t n = 0;
      for (const scene::FrameItem& it : shown.items) {
        if (it.background)
          continue;
        for (const glm::vec3& pos : it.mesh->positions) {
          const dvec3 x = dvec3(it.worldFromObject * projection::dvec4(dvec3(pos), 1.0));
          const double e =
              1e3 * glm::length(seenOnWindow(v, v.VP, x) - seenOnWindow(v, s.viewing.eye, x));
          pMax = std::max(pMax, e);
          pSum += e;
          ++n;
        }
      }
      const std::string file = fmt::format("eye_{}_direct.png", viewer.name);
      const std::string diffFile = fmt::format("eye_{}_diff.png", viewer.name);
      scene::writeRgba8(out.temp(file), winW, winH, img.rgbaTopDown());
      scene::writeRgba8(out.temp(diffFile), winW, winH, diff.map.rgbaTopDown());
      eyes.push_back({{"viewer", viewer.name},
                      {"offset_m", viewer.offset},
                      {"mean_difference", diff.mean},
                      {"fraction_off", diff.fraction},
                      {"parallax_max_mm", pMax},
                      {"parallax_mean_mm", n ? pSum / static_cast<double>(n) : 0.0},
                      {"files", {{"direct", file}, {"difference", diffFile}}}});
      lines +=
          fmt::format("  {:<14} {:>5.3f} m aside: mean difference {:5.2f}/255, {:5.2f} % of "
                      "pixels off by > {}/255; parallax on the window max {:.1f} mm\n",
                      viewer.name, viewer.offset, diff.mean, 100.0 * diff.fraction, kOff, pMax);
    }
    report["eye"] = {{"table", "eye_table.png"}, {"viewers", eyes}};
  }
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
