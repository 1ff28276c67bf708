#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include <fmt/format.h>
#include <rtb/json.h>
#include <rtb/lod.h>
#include <rtb/outputs.h>
#include <rtb/sheet.h>

#include <projection/errors.h>
#include <projection/site.h>
#include <raster/framebuffer.h>
#include <scene/calibration.h>
#include <scene/phantom.h>
#include <scene/photographs.h>

namespace rtb {
namespace {

using glm::dvec3;
using nlohmann::ordered_json;

// The study's images: the window's proportions (0.6 x 1.6 m on the default site) at
// 1024 pixels along its height.
glm::ivec2 studySize(const projection::Viewing& v) {
  constexpr int kLong = 1024;
  return v.height >= v.width
             ? glm::ivec2(std::max(8, int(std::lround(kLong * v.width / v.height))), kLong)
             : glm::ivec2(kLong, std::max(8, int(std::lround(kLong * v.height / v.width))));
}

// The view colours of Fig. 7: frontal, left, right.
constexpr glm::vec4 kViewColor[scene::kPhotoViews] = {
    {0.86f, 0.30f, 0.22f, 1.0f}, {0.30f, 0.70f, 0.32f, 1.0f}, {0.26f, 0.42f, 0.86f, 1.0f}};

reference::Image viewColouring(const scene::FrameSpec& view, const scene::TexturedMesh& tm) {
  std::vector<glm::vec4> colors(tm.mesh.positions.size());
  for (size_t t = 0; t < tm.view.size(); ++t)
    for (int k = 0; k < 3; ++k)
      colors[tm.mesh.indices[3 * t + k]] = kViewColor[tm.view[t]];
  std::vector<raster::DrawCall> draws = scene::drawCalls(view);
  draws[0].colors = colors;
  draws[0].state.shading = raster::Shading::Lambert;
  draws[0].state.color = glm::vec4(1.0f);
  return reference::renderOurs(view, draws);
}

// The object's pixels of `im` in grey, the background texels in red.
reference::Image backgroundMap(const reference::Image& im, const std::vector<uint8_t>& bg) {
  reference::Image m = im;
  for (size_t k = 0; k < im.color.size(); ++k) {
    if (im.prim[k] == raster::kNoPrimitive) {
      m.color[k] = raster::packRgba8(255, 255, 255, 255);
      continue;
    }
    const uint32_t c = im.color[k];
    const auto y =
        static_cast<uint32_t>(0.6 * (0.299 * double(c & 0xFF) + 0.587 * double((c >> 8) & 0xFF) +
                                     0.114 * double((c >> 16) & 0xFF)) +
                              90.0);
    m.color[k] = bg[k] ? raster::packRgba8(230, 20, 20, 255) : raster::packRgba8(y, y, y, 255);
  }
  return m;
}

double percentOf(uint64_t n, uint64_t full) {
  return 100.0 * double(n) / double(full);
}

// The ladder's levels shown in the pictures: nearest to 100, 50, 20, 5 and 2 %.
std::vector<size_t> pictureLevels(const std::vector<uint64_t>& ladder) {
  std::vector<size_t> out;
  for (double want : {100.0, 50.0, 20.0, 5.0, 2.0}) {
    size_t best = 0;
    for (size_t i = 0; i < ladder.size(); ++i)
      if (std::abs(percentOf(ladder[i], ladder[0]) - want) <
          std::abs(percentOf(ladder[best], ladder[0]) - want))
        best = i;
    if (std::find(out.begin(), out.end(), best) == out.end())
      out.push_back(best);
  }
  return out;
}

// The bounding box (x, y from the bottom, width, height) of the drawn pixels, grown by
// `margin` and kept in the image.
glm::ivec4 objectBox(const reference::Image& im, int margin) {
  int x0 = im.width, y0 = im.height, x1 = -1, y1 = -1;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (im.prim[im.index(x, y)] != raster::kNoPrimitive)
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  if (x1 < 0)
    return {0, 0, im.width, im.height};
  x0 = std::max(0, x0 - margin), y0 = std::max(0, y0 - margin);
  x1 = std::min(im.width - 1, x1 + margin), y1 = std::min(im.height - 1, y1 + margin);
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

reference::Image cropped(const reference::Image& im, const glm::ivec4& b) {
  reference::Image out(b.z, b.w);
  for (int y = 0; y < b.w; ++y)
    for (int x = 0; x < b.z; ++x) {
      const size_t from = im.index(b.x + x, b.y + y), to = out.index(x, y);
      out.color[to] = im.color[from], out.depth[to] = im.depth[from], out.prim[to] = im.prim[from];
    }
  return out;
}

std::string dB(double v) {
  return std::isfinite(v) ? fmt::format("{:.2f}", v) : "inf";
}

} // namespace

std::vector<StudyEye> studyEyes(const projection::Site& site) {
  const projection::Viewing v = projection::computeViewing(site.viewing);
  std::vector<StudyEye> eyes{{"default", v.VP}};
  for (double deg : {120.0, -120.0}) {
    const double a = glm::radians(deg);
    const dvec3 r = v.VP - v.C;
    const double x = glm::dot(r, v.h), y = glm::dot(r, v.u), z = glm::dot(r, v.n);
    const dvec3 turned = v.C + (std::cos(a) * x - std::sin(a) * y) * v.h +
                         (std::sin(a) * x + std::cos(a) * y) * v.u + z * v.n;
    eyes.push_back({fmt::format("gallery{:+.0f}", deg), turned});
  }
  return eyes;
}

scene::FrameSpec outerLayerView(const scene::FrameSpec& frame, const dvec3& eye, int width,
                                int height, const scene::TexturedMesh& mesh) {
  projection::Site site = frame.site.site;
  site.viewing.eye = eye;
  site.keystone = projection::KeystoneMode::None;
  site.zRow.reset();
  scene::FrameSpec v = scene::withSite(frame, site);
  v.width = width, v.height = height;
  const std::string_view linen = scene::phantomObjects()[size_t(scene::PhantomObject::Linen)].name;
  auto it = std::find_if(v.items.begin(), v.items.end(), [&](const scene::FrameItem& i) {
    return i.name == linen && i.uvs != nullptr;
  });
  if (it == v.items.end())
    throw std::invalid_argument("rtb lod: the frame has no phantom linen");
  scene::FrameItem item = *it;
  item.mesh = &mesh.mesh;
  item.uvs = &mesh.uvs;
  item.planes.clear();
  item.primitiveBase = 0;
  v.items = {item};
  return v;
}

std::vector<uint8_t> backgroundTexels(const scene::FrameSpec& view, const reference::Image& im,
                                      const scene::TexturedMesh& tm,
                                      const std::vector<uint32_t>& photographs) {
  const uint32_t backdrop = raster::packRgba8(scene::kPhotoBackground.r, scene::kPhotoBackground.g,
                                              scene::kPhotoBackground.b, 255);
  const projection::Viewing& v = view.site.viewing;
  const glm::dmat4& world = view.items[0].worldFromObject;
  std::vector<uint8_t> out(im.color.size(), 0);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const size_t k = im.index(x, y);
      const uint32_t t = im.prim[k];
      if (t == raster::kNoPrimitive)
        continue;
      const uint32_t* idx = &tm.mesh.indices[3 * size_t(t)];
      const dvec3 a(world * glm::dvec4(glm::dvec3(tm.mesh.positions[idx[0]]), 1.0)),
          b(world * glm::dvec4(glm::dvec3(tm.mesh.positions[idx[1]]), 1.0)),
          c(world * glm::dvec4(glm::dvec3(tm.mesh.positions[idx[2]]), 1.0));
      const dvec3 q0 = v.windowPoint({(x + 0.5) / im.width * 2 - 1, (y + 0.5) / im.height * 2 - 1});
      const dvec3 ray = q0 - v.VP, n = glm::cross(b - a, c - a);
      const dvec3 q = v.VP + glm::dot(n, a - v.VP) / glm::dot(n, ray) * ray;
      const double area = glm::dot(n, n);
      double wa = glm::dot(glm::cross(c - b, q - b), n) / area;
      double wb = glm::dot(glm::cross(a - c, q - c), n) / area;
      wa = std::clamp(wa, 0.0, 1.0), wb = std::clamp(wb, 0.0, 1.0 - wa);
      const glm::dvec2 uv = wa * glm::dvec2(tm.uvs[idx[0]]) + wb * glm::dvec2(tm.uvs[idx[1]]) +
                            (1 - wa - wb) * glm::dvec2(tm.uvs[idx[2]]);
      const int s =
          std::clamp(int(std::floor(uv.x * scene::kCompositeSize)), 0, scene::kCompositeSize - 1);
      const int r =
          std::clamp(int(std::floor(uv.y * scene::kCompositeSize)), 0, scene::kCompositeSize - 1);
      out[k] = photographs[size_t(r) * scene::kCompositeSize + s] == backdrop;
    }
  return out;
}

LevelQuality measureLevel(const scene::FrameSpec& frame, const dvec3& eye, int width, int height,
                          const reference::Image& full, const scene::TexturedMesh& carried,
                          const scene::TexturedMesh& reprojected) {
  const std::vector<uint32_t>& photos = frame.instance->phantom->photographs;
  LevelQuality q;
  auto one = [&](const scene::TexturedMesh& tm, double& psnr, double& ssim, double& bg) {
    const scene::FrameSpec view = outerLayerView(frame, eye, width, height, tm);
    const reference::Image im = reference::renderOurs(view);
    std::vector<uint8_t> mask(im.color.size());
    size_t drawn = 0;
    for (size_t k = 0; k < mask.size(); ++k) {
      mask[k] = im.prim[k] != raster::kNoPrimitive || full.prim[k] != raster::kNoPrimitive;
      drawn += im.prim[k] != raster::kNoPrimitive;
    }
    psnr = reference::psnr(full, im, mask);
    ssim = reference::ssim(full, im, mask);
    const std::vector<uint8_t> b = backgroundTexels(view, im, tm, photos);
    bg = drawn ? double(std::count(b.begin(), b.end(), 1)) / double(drawn) : 0.0;
  };
  one(carried, q.psnrCarried, q.ssimCarried, q.backgroundCarried);
  one(reprojected, q.psnrReprojected, q.ssimReprojected, q.backgroundReprojected);
  return q;
}

namespace {

// What rtb lod measures: the scene's frame time at each level, each level's two texturings
// and their quality from each eye, and the calibration.
struct Study {
  scene::LodChoice choice;
  std::vector<uint64_t> ladder; // the levels' linen triangles, the full mesh first
  std::vector<StudyEye> eyes;
  glm::ivec2 size{0};
  struct Level {
    scene::TexturedMesh carried, reprojected;
  };
  std::vector<Level> levels;
  std::vector<std::vector<LevelQuality>> quality; // [eye][level]
  std::vector<reference::Image> fullImages;       // (a), per eye
  scene::CalibrationReport calibration;           // when asked for
  double percent(size_t level) const { return percentOf(ladder[level], ladder[0]); }
};

Study measure(const LodRequest& req, scene::FrameSpec& frame, const FrameRequest& fr,
              const std::array<scene::PhotoCamera, scene::kPhotoViews>& cameras,
              const std::array<scene::PhotoCamera, scene::kPhotoViews>& truth, double target) {
  const scene::Phantom& ph = *frame.instance->phantom;
  const scene::Mesh& linen = ph[scene::PhantomObject::Linen];
  Study st;
  // The frame times of the whole scene, the linen at each level.
  st.choice = scene::adaptOuterLayer(frame, target, {.isa = fr.isa, .threads = fr.threads});
  for (const scene::LodTiming& l : st.choice.levels)
    st.ladder.push_back(l.triangles);

  // The study: every level from every eye.
  st.eyes = studyEyes(frame.site.site);
  st.size = studySize(frame.site.viewing);
  for (uint64_t n : st.ladder) {
    const scene::LodMesh lm = scene::meshAtLevel(linen, ph.linenChain, n);
    st.levels.push_back(
        {scene::carriedTexture(ph.linenTextured, lm), scene::reprojectedTexture(lm, cameras)});
  }
  st.quality.resize(st.eyes.size());
  for (size_t e = 0; e < st.eyes.size(); ++e) {
    const dvec3 eye = st.eyes[e].eye;
    st.fullImages.push_back(
        reference::renderOurs(outerLayerView(frame, eye, st.size.x, st.size.y, ph.linenTextured)));
    for (const Study::Level& l : st.levels)
      st.quality[e].push_back(measureLevel(frame, eye, st.size.x, st.size.y, st.fullImages[e],
                                           l.carried, l.reprojected));
  }

  // Calibration: from the camera file given, else from the true cameras perturbed.
  if (req.calibrate)
    st.calibration = scene::calibrateCameras(
        scene::photographedOuterLayer(ph.budget), linen, ph.silhouettes, ph.silhouetteSamples,
        req.cameras.empty() ? scene::perturbCameras(truth, 1) : cameras, truth);
  return st;
}

// The --json document (and lod.json).
ordered_json report(const Study& st, const LodRequest& req, double target, uint64_t full) {
  const scene::LodChoice& choice = st.choice;
  ordered_json j;
  j["target_fps"] = target;
  j["margin"] = scene::kLodMargin;
  j["budget_ms"] = choice.budgetMs;
  j["met"] = choice.met;
  j["chosen"] = {{"triangles", choice.levels[choice.chosen].triangles},
                 {"ms", choice.levels[choice.chosen].ms}};
  ordered_json others = ordered_json::array();
  for (double fps : {23.0, 60.0, 120.0}) {
    const scene::LodChoice c = scene::chooseLod(choice.levels, fps);
    others.push_back({{"target_fps", fps},
                      {"triangles", c.levels[c.chosen].triangles},
                      {"ms", c.levels[c.chosen].ms},
                      {"met", c.met}});
  }
  j["choices"] = others;
  j["full_triangles"] = full;
  j["image_size"] = {st.size.x, st.size.y};
  ordered_json eyesJson = ordered_json::array();
  for (const StudyEye& e : st.eyes)
    eyesJson.push_back({{"name", e.name}, {"eye", jsonVec(e.eye)}});
  j["eyes"] = eyesJson;
  ordered_json lv = ordered_json::array();
  for (size_t i = 0; i < st.ladder.size(); ++i) {
    const LevelQuality& q = st.quality[0][i];
    ordered_json byEye = ordered_json::array();
    for (size_t e = 0; e < st.eyes.size(); ++e) {
      const LevelQuality& qe = st.quality[e][i];
      byEye.push_back({{"eye", st.eyes[e].name},
                       {"psnr_carried", jsonNumber(qe.psnrCarried)},
                       {"psnr_reprojected", jsonNumber(qe.psnrReprojected)},
                       {"ssim_carried", qe.ssimCarried},
                       {"ssim_reprojected", qe.ssimReprojected},
                       {"background_fraction", qe.backgroundReprojected},
                       {"background_fraction_carried", qe.backgroundCarried}});
    }
    lv.push_back({{"triangles", st.ladder[i]},
                  {"percent", st.percent(i)},
                  {"ms", choice.levels[i].ms},
                  {"psnr_carried", jsonNumber(q.psnrCarried)},
                  {"psnr_reprojected", jsonNumber(q.psnrReprojected)},
                  {"ssim_carried", q.ssimCarried},
                  {"ssim_reprojected", q.ssimReprojected},
                  {"background_fraction", q.backgroundReprojected},
                  {"background_fraction_carried", q.backgroundCarried},
                  {"by_eye", byEye}});
  }
  j["levels"] = lv;
  if (req.calibrate) {
    const scene::CalibrationReport& cal = st.calibration;
    ordered_json cams = ordered_json::array();
    for (const scene::CameraFit& f : cal.cameras)
      cams.push_back({{"name", f.name},
                      {"start",
                       {{"focal_error_mm", f.startFocalErrorMm},
                        {"image_shift_error_px", f.startShiftErrorPx},
                        {"scale_error", f.startScaleError},
                        {"iou", f.startIou}}},
                      {"focal_error_mm", f.focalErrorMm},
                      {"image_shift_error_px", f.shiftErrorPx},
                      {"scale_error", f.scaleError},
                      {"reprojection_error_px", f.imageErrorPx},
                      {"iou", f.iou},
                      {"focal_point", jsonVec(f.fitted.focal)},
                      {"shift_px", jsonVec(f.fitted.shift)},
                      {"scale", f.fitted.scale},
                      {"silhouettes_drawn", f.evaluations}});
    j["calibration"] = {{"focal_error_mm", cal.focalErrorMm},
                        {"image_shift_error_px", cal.shiftErrorPx},
                        {"reprojection_error_px", cal.imageErrorPx},
                        {"iou", cal.iou},
                        {"cameras", cams}};
  }
  return j;
}

// The table: every eye and level as CSV, the default eye's as Markdown.
struct Tables {
  std::string csv, md;
};
Tables tables(const Study& st) {
  Tables t;
  t.csv = "eye,triangles,percent,ms,psnr_carried,psnr_reprojected,ssim_carried,"
          "ssim_reprojected,background_fraction,background_fraction_carried\n";
  t.md =
      "| level | triangles | ms (scene) | PSNR (b) | PSNR (c) | SSIM (b) | SSIM (c) | background "
      "(c) |\n|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (size_t e = 0; e < st.eyes.size(); ++e)
    for (size_t i = 0; i < st.ladder.size(); ++i) {
      const LevelQuality& q = st.quality[e][i];
      const double ms = st.choice.levels[i].ms;
      t.csv += fmt::format("{},{},{:.2f},{:.3f},{},{},{:.5f},{:.5f},{:.6f},{:.6f}\n",
                           st.eyes[e].name, st.ladder[i], st.percent(i), ms, dB(q.psnrCarried),
                           dB(q.psnrReprojected), q.ssimCarried, q.ssimReprojected,
                           q.backgroundReprojected, q.backgroundCarried);
      if (e == 0)
        t.md +=
            fmt::format("| {:.1f} % | {} | {:.2f} | {} | {} | {:.4f} | {:.4f} | {:.5f} |\n",
                        st.percent(i), st.ladder[i], ms, dB(q.psnrCarried), dB(q.psnrReprojected),
                        q.ssimCarried, q.ssimReprojected, q.backgroundReprojected);
    }
  return t;
}

// The plot: PSNR, SSIM and the background fraction over the level, per eye.
std::vector<PlotPanel> plot(const Study& st) {
  std::vector<PlotPanel> panels(3);
  const char* titles[] = {"PSNR against (a)", "SSIM against (a)", "texels of the backdrop"};
  const char* yLabels[] = {"dB", "SSIM", "% of the object's pixels"};
  double psnrMax = 0, psnrMin = 1e9, bgMax = 0;
  for (const auto& qe : st.quality)
    for (const LevelQuality& q : qe) {
      for (double v : {q.psnrCarried, q.psnrReprojected})
        if (std::isfinite(v))
          psnrMax = std::max(psnrMax, v), psnrMin = std::min(psnrMin, v);
      bgMax = std::max({bgMax, q.backgroundReprojected, q.backgroundCarried});
    }
  const std::array<double, 3> eyeColor[3] = {
      {0.80, 0.25, 0.15}, {0.15, 0.45, 0.75}, {0.2, 0.6, 0.3}};
  for (int p = 0; p < 3; ++p) {
    PlotPanel& pn = panels[p];
    pn.title = titles[p], pn.yLabel = yLabels[p], pn.xLabel = "level (% of the outer layer)";
    pn.logX = true, pn.xMin = 1.5, pn.xMax = 100;
    pn.yMin = p == 0 ? std::floor(psnrMin / 5) * 5 : 0.0;
    pn.yMax = p == 0   ? std::ceil(psnrMax / 5) * 5 + 5
              : p == 1 ? 1.0
                       : std::max(0.01, 125.0 * bgMax);
    for (size_t e = 0; e < st.eyes.size(); ++e)
      for (int variant = 0; variant < 2; ++variant) {
        PlotSeries s;
        s.name = fmt::format("{} {}", variant == 0 ? "(b) carried" : "(c) re-projected",
                             st.eyes[e].name);
        s.rgb = eyeColor[e % 3];
        s.dashed = variant == 0;
        for (size_t i = 0; i < st.ladder.size(); ++i) {
          const LevelQuality& q = st.quality[e][i];
          s.x.push_back(st.percent(i));
          s.y.push_back(p == 0 ? (variant ? q.psnrReprojected : q.psnrCarried)
                        : p == 1
                            ? (variant ? q.ssimReprojected : q.ssimCarried)
                            : 100.0 * (variant ? q.backgroundReprojected : q.backgroundCarried));
        }
        pn.series.push_back(std::move(s));
      }
  }
  return panels;
}

// The pictures, into out's temporary files: per eye (a), (b) and (c) at the levels shown
// and their backdrop maps; Fig. 7.
void pictures(const Study& st, const scene::FrameSpec& frame, const scene::Phantom& ph,
              const std::vector<size_t>& shown, Outputs& out) {
  const double scale = 0.75;
  const glm::ivec2 size = st.size;
  std::vector<glm::ivec4> boxes; // per eye: the object's pixels in (a), and a margin
  for (const reference::Image& im : st.fullImages)
    boxes.push_back(objectBox(im, 8));
  for (size_t e = 0; e < st.eyes.size(); ++e) {
    const glm::ivec4 box = boxes[e];
    const dvec3 eye = st.eyes[e].eye;
    const double cw = std::max(box.z * scale, 150.0) + 12, chh = box.w * scale + 40;
    Sheet sheet(int(cw * 3), int(chh * double(shown.size()) + 30));
    Sheet bgSheet(int(cw * 3), int(chh * double(shown.size()) + 30));
    sheet.text(fmt::format("The outer layer from the {} eye: (a) full, (b) carried, (c) "
                           "re-projected",
                           st.eyes[e].name),
               8, 20, 14, true);
    bgSheet.text(fmt::format("Backdrop texels (red), {} eye", st.eyes[e].name), 8, 20, 14, true);
    for (size_t r = 0; r < shown.size(); ++r) {
      const size_t i = shown[r];
      const double y = 30 + double(r) * chh;
      const char* label[] = {"(a) full", "(b) carried", "(c) re-projected"};
      const scene::TexturedMesh* tms[] = {&ph.linenTextured, &st.levels[i].carried,
                                          &st.levels[i].reprojected};
      for (int c = 0; c < 3; ++c) {
        const scene::FrameSpec view = outerLayerView(frame, eye, size.x, size.y, *tms[c]);
        const reference::Image im = c == 0 ? st.fullImages[e] : reference::renderOurs(view);
        sheet.image(cropped(im, box), double(c) * cw + 6, y + 24, scale);
        const LevelQuality& q = st.quality[e][i];
        const std::string caption =
            c == 0 ? fmt::format("{} ({} triangles)", label[c], st.ladder[0])
            : c == 1
                ? fmt::format("{} {:.1f} %: {} dB", label[c], st.percent(i), dB(q.psnrCarried))
                : fmt::format("{} {:.1f} %: {} dB", label[c], st.percent(i), dB(q.psnrReprojected));
        sheet.text(caption, double(c) * cw + 6, y + 18, 12);
        if (c > 0 || r == 0) {
          const std::vector<uint8_t> bg = backgroundTexels(view, im, *tms[c], ph.photographs);
          bgSheet.image(cropped(backgroundMap(im, bg), box), double(c) * cw + 6, y + 24, scale);
          const double level = c == 0 ? 100.0 : st.percent(i);
          const double f = c == 0   ? st.quality[e][0].backgroundReprojected
                           : c == 1 ? q.backgroundCarried
                                    : q.backgroundReprojected;
          bgSheet.text(fmt::format("{} {:.1f} %: {:.3f} %", label[c], level, 100.0 * f),
                       double(c) * cw + 6, y + 18, 12);
        }
      }
    }
    sheet.writePng(out.temp(fmt::format("levels_{}.png", st.eyes[e].name)));
    bgSheet.writePng(out.temp(fmt::format("background_{}.png", st.eyes[e].name)));
  }
  // Fig. 7: the surface coloured by the view each triangle takes, full and at 10 %.
  size_t tenth = 0;
  for (size_t i = 0; i < st.ladder.size(); ++i)
    if (std::abs(st.percent(i) - 10.0) < std::abs(st.percent(tenth) - 10.0))
      tenth = i;
  const glm::ivec4 box = boxes[0];
  const double cw = std::max(box.z * scale, 150.0) + 12, chh = box.w * scale + 40;
  Sheet fig(int(std::max(cw * 2, 330.0)), int(chh + 50));
  fig.text("The view each triangle takes (Fig. 7)", 8, 20, 14, true);
  fig.text("frontal red, left green, right blue", 8, 38, 12);
  const scene::TexturedMesh* tms[] = {&ph.linenTextured, &st.levels[tenth].reprojected};
  for (int c = 0; c < 2; ++c) {
    const scene::FrameSpec view = outerLayerView(frame, st.eyes[0].eye, size.x, size.y, *tms[c]);
    fig.image(cropped(viewColouring(view, *tms[c]), box), double(c) * cw + 6, 74, scale);
    fig.text(fmt::format("{} triangles ({:.1f} %)", tms[c]->mesh.triangles(),
                         percentOf(tms[c]->mesh.triangles(), st.ladder[0])),
             double(c) * cw + 6, 66, 12);
  }
  fig.writePng(out.temp("fig7_views.png"));
}

// What rtb lod prints.
std::string summary(const Study& st, const LodRequest& req, double target,
                    const std::vector<size_t>& shown) {
  const scene::LodChoice& choice = st.choice;
  const size_t half = shown.size() > 1 ? shown[1] : 0;
  std::string levelsTried;
  for (const scene::LodTiming& l : choice.levels)
    levelsTried += fmt::format(" {}:{:.2f}", l.triangles, l.ms);
  std::string s = fmt::format(
      "rtb lod: levels tried (linen triangles: ms of the scene):{}\nrtb lod: {:g} Hz (frame time "
      "within {:.0f} % of {:.2f} ms = {:.2f} ms): {} linen triangles, {:.2f} ms{}\nrtb lod: at "
      "{:.0f} %: PSNR carried {} dB, re-projected {} dB; backdrop texels {:.4f} % at 2 %; wrote "
      "{}/lod.json, lod.csv, lod.md, lod_plot.svg, pictures",
      levelsTried, target, 100 * scene::kLodMargin, 1000.0 / target, choice.budgetMs,
      choice.levels[choice.chosen].triangles, choice.levels[choice.chosen].ms,
      choice.met ? "" : " (no level meets it: the smallest)", st.percent(half),
      dB(st.quality[0][half].psnrCarried), dB(st.quality[0][half].psnrReprojected),
      100.0 * st.quality[0].back().backgroundReprojected, req.outDir);
  if (req.calibrate)
    s += fmt::format("\nrtb lod: calibration from {}: focal points within {:.2f} mm, "
                     "shifts within {:.3f} px, pictures registered within {:.3f} px, silhouette "
                     "IoU {:.5f}",
                     req.cameras.empty() ? "perturbed cameras" : req.cameras,
                     st.calibration.focalErrorMm, st.calibration.shiftErrorPx,
                     st.calibration.imageErrorPx, st.calibration.iou);
  return s;
}

} // namespace

LodResult runLod(const LodRequest& req) {
  if (req.targetFps < 0.0 || !std::isfinite(req.targetFps) || req.targetFps > scene::kMaxTargetFps)
    throw projection::InputError("--target-fps", 0, "",
                                 fmt::format("{:g}: must be above 0 and at most {:g} frames per "
                                             "second",
                                             req.targetFps, scene::kMaxTargetFps));
  checkOutputDirectory(req.outDir);
  // The cameras the photographs were taken with, and those the levels are re-projected
  // with (a camera file's, when given).
  const std::array<scene::PhotoCamera, scene::kPhotoViews>& truth = scene::photoCameras();
  const std::array<scene::PhotoCamera, scene::kPhotoViews> cameras =
      req.cameras.empty() ? truth : scene::loadCameras(req.cameras);
  FrameRequest fr = req.frame;
  scene::FrameSpec frame = describeInputs(fr);
  if (!frame.instance->phantom || scene::outerLayerTriangles(frame) == 0)
    throw projection::InputError(
        frame.sceneFile, 0, "mesh",
        "the scene draws no phantom linen: adaptive detail is the linen's");
  const scene::Phantom& ph = *frame.instance->phantom;
  const double target = req.targetFps > 0.0 ? req.targetFps : 23.0;

  const Study st = measure(req, frame, fr, cameras, truth, target);
  LodResult r;
  r.report = report(st, req, target, ph[scene::PhantomObject::Linen].triangles());
  const Tables t = tables(st);
  const std::vector<size_t> shown = pictureLevels(st.ladder);
  Outputs out(req.outDir);
  try {
    pictures(st, frame, ph, shown, out);
    writePlot(plot(st), out.temp("lod_plot.svg"), out.temp("lod_plot.png"));
    std::ofstream(out.temp("lod.csv")) << t.csv;
    std::ofstream(out.temp("lod.md")) << t.md;
    std::ofstream(out.temp("lod.json")) << r.report.dump(2) << "\n";
    out.commit();
  } catch (const projection::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw projection::InputError(req.outDir, 0, "", e.what());
  }
  r.summary = summary(st, req, target, shown);
  return r;
}

} // namespace rtb
