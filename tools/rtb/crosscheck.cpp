#include <fstream>

#include <fmt/format.h>
#include <rtb/crosscheck.h>
#include <rtb/outputs.h>
#include <rtb/render.h>

#include <projection/errors.h>
#include <reference/embree.h>
#include <scene/image_io.h>

namespace rtb {
namespace {

using nlohmann::ordered_json;

std::string_view className(reference::PixelClass c) {
  return c == reference::PixelClass::Full   ? "FULL"
         : c == reference::PixelClass::None ? "NONE"
                                            : "PARTIAL";
}

ordered_json comparisonJson(const OracleResult& o) {
  const reference::Comparison& c = o.comparison;
  ordered_json mism = ordered_json::array();
  for (const reference::Mismatch& m : c.mismatches)
    mism.push_back({{"x", m.x},
                    {"y", m.y},
                    {"class", className(m.cls)},
                    {"expected", m.expected},
                    {"ours", m.ours},
                    {"theirs", m.theirs}});
  return {{"renderer", c.oracle},
          {"pixels_compared", c.pixels - c.partial},
          {"full", c.full},
          {"none", c.none},
          {"partial", c.partial},
          {"full_mismatches", c.fullMismatches},
          {"none_mismatches", c.noneMismatches},
          {"mismatches_listed", mism},
          {"depth",
           {{"compared", c.depthCompared},
            {"over_bound", c.depthOverBound},
            {"max_error", c.maxDepthError},
            {"bound_at_max", c.boundAtMax},
            {"max_error_over_bound", c.maxDepthRatio}}},
          {"color",
           {{"compared", c.colorCompared},
            {"over_1_255", c.colorOver1},
            {"over_2_255", c.colorOver2},
            {"max_255", c.colorMax},
            {"ok", c.colorOk()}}},
          {"textured",
           {{"compared", c.texturedCompared},
            {"over_2_255", c.texturedOver2},
            {"over_8_255", c.texturedOver8},
            {"max_255", c.texturedMax},
            {"mean_255", c.texturedMean},
            {"ok", c.texturedOk()}}},
          {"coverage_ok", c.coverageOk()},
          {"depth_ok", c.depthOk()},
          {"ok", c.ok()}};
}

std::string percent(size_t part, size_t whole) {
  return whole ? fmt::format("{:.2f} %", 100.0 * double(part) / double(whole)) : "-";
}

} // namespace

CrosscheckResult crosscheck(const scene::FrameSpec& frame, const CrosscheckRequest& req) {
  CrosscheckResult r;
  r.coverage = reference::classify(frame);
  r.ours = reference::renderOurs(frame, {.isa = req.frame.isa, .threads = req.frame.threads});
  if (req.embree)
    r.oracles.push_back({"embree", 1, {}, reference::renderEmbree(frame)});
  if (req.gl)
    r.oracles.push_back({"gl", 2, {}, reference::renderGl(frame, req.glDriver)});
  r.ok = true;
  ordered_json oracles = ordered_json::object();
  const reference::Coverage& cov = r.coverage;
  r.summary = fmt::format(
      "rtb crosscheck: {}x{}, keystone {}, {} triangles; coverage {} FULL, {} NONE, {} PARTIAL "
      "(edge band {:.5f} px)\n",
      frame.width, frame.height, projection::toString(frame.site.keystone.mode), frame.primitives(),
      cov.count(reference::PixelClass::Full), cov.count(reference::PixelClass::None),
      cov.count(reference::PixelClass::Partial), reference::kEdgeBand);
  for (OracleResult& o : r.oracles) {
    o.comparison = reference::compare(frame, cov, r.ours, o.image, o.snapping);
    const reference::Comparison& c = o.comparison;
    r.ok = r.ok && c.ok();
    ordered_json j = comparisonJson(o);
    if (o.name == "gl") {
      const reference::GlInfo info = reference::glInfo(req.glDriver);
      j["gl_renderer"] = info.renderer;
      j["gl_version"] = info.version;
    }
    oracles[o.name] = j;
    r.summary += fmt::format(
        "  {:<6} {}\n         FULL/NONE mismatches {}/{}; depth max {:.3g} (bound there {:.3g}, "
        "{} over); colour >1/255 {}, max {}/255; textured >8/255 {}, max {}/255 - {}\n",
        o.name, c.oracle, c.fullMismatches, c.noneMismatches, c.maxDepthError, c.boundAtMax,
        c.depthOverBound, percent(c.colorOver1, c.colorCompared), c.colorMax,
        percent(c.texturedOver8, c.texturedCompared), c.texturedMax, c.ok() ? "pass" : "FAIL");
    for (const reference::Mismatch& m : c.mismatches)
      r.summary += fmt::format("         {} pixel ({}, {}): expected {}, ours {}, theirs {}\n",
                               className(m.cls), m.x, m.y, m.expected, m.ours, m.theirs);
  }
  r.report = {{"site", frame.site.site.file},
              {"scene", frame.sceneFile},
              {"size", {frame.width, frame.height}},
              {"keystone_mode", projection::toString(frame.site.keystone.mode)},
              {"triangles", frame.primitives()},
              {"edge_band_px", reference::kEdgeBand},
              {"ours", r.ours.renderer},
              {"coverage",
               {{"pixels", cov.cls.size()},
                {"full", cov.count(reference::PixelClass::Full)},
                {"none", cov.count(reference::PixelClass::None)},
                {"partial", cov.count(reference::PixelClass::Partial)}}},
              {"oracles", oracles},
              {"ok", r.ok}};
  return r;
}

CrosscheckResult runCrosscheck(const CrosscheckRequest& req) {
  const scene::FrameSpec frame = describeInputs(req.frame);
  CrosscheckResult r = crosscheck(frame, req);
  Outputs out(req.outDir);
  try {
    scene::writeRgba8(out.temp("ours.png"), frame.width, frame.height, r.ours.rgba());
    for (const OracleResult& o : r.oracles) {
      scene::writeRgba8(out.temp(o.name + ".png"), frame.width, frame.height, o.image.rgba());
      scene::writeRgba8(out.temp("diff_" + o.name + ".png"), frame.width, frame.height,
                        reference::diffImage(r.coverage, r.ours, o.image, frame, o.snapping));
    }
    std::ofstream(out.temp("crosscheck.json")) << r.report.dump(2) << "\n";
    out.commit();
  } catch (const projection::InputError&) {
    throw;
  } catch (const std::exception& e) { // an image library's error: the directory is at fault
    throw projection::InputError(req.outDir, 0, "", e.what());
  }
  r.summary += fmt::format("rtb crosscheck: {} (wrote {}/crosscheck.json, ours.png, diff_*.png)",
                           r.ok ? "pass" : "FAIL", req.outDir);
  return r;
}

} // namespace rtb
