#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <rtb/json.h>
#include <rtb/outputs.h>
#include <rtb/render.h>

#include <projection/errors.h>
#include <projection/site.h>
#include <raster/pipeline.h>
#include <raster/resolve.h>
#include <scene/frame.h>
#include <scene/image_io.h>
#include <scene/mesh.h>
#include <scene/phantom.h>
#include <scene/scene_file.h>

namespace rtb {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

} // namespace

scene::FrameSpec describeInputs(const FrameRequest& req) {
  scene::Scene sc = !req.scene.empty()  ? scene::loadScene(req.scene)
                    : !req.mesh.empty() ? scene::meshScene(req.mesh)
                                        : scene::defaultScene();
  if (req.phantomTriangles > 0)
    sc.phantomTriangles = req.phantomTriangles;
  if (req.lodTriangles > 0 || req.targetFps > 0.0) { // the command line's over the scene's
    sc.lodTriangles = req.lodTriangles;
    sc.targetFps = req.targetFps;
  }
  const std::string siteFile = !req.site.empty() ? req.site : sc.resolve(sc.site);
  const projection::Site site =
      siteFile.empty() ? projection::defaultSite() : projection::loadSite(siteFile);
  scene::FrameSpec frame;
  try {
    frame = scene::describeFrame(sc, site, req.width, req.height);
  } catch (const projection::InputError& e) {
    if (e.field() == "lod_triangles" && req.lodTriangles > 0)
      throw projection::InputError(fmt::format("--lod-triangles {}", req.lodTriangles), 0, "",
                                   e.reason());
    throw;
  }
  if (sc.targetFps > 0.0) {
    if (scene::outerLayerTriangles(frame) == 0)
      throw projection::InputError(
          req.targetFps > 0.0 ? "--target-fps" : sc.file, 0,
          req.targetFps > 0.0 ? "" : "target_fps",
          "adaptive detail is the phantom's linen, and the scene has none");
    scene::adaptOuterLayer(frame, sc.targetFps, {.isa = req.isa, .threads = req.threads});
  }
  return frame;
}

RenderResult runRender(const RenderRequest& req) {
  // Everything that can be wrong with the input is found before anything is written.
  const scene::FrameSpec frame = describeInputs(req.frame);
  const int width = frame.width, height = frame.height;
  const projection::SiteProjection& sp = frame.site;
  const std::vector<raster::DrawCall> draws = scene::drawCalls(frame);

  ordered_json meshesJson = ordered_json::array();
  ordered_json planesJson = ordered_json::array();
  for (size_t i = 0; i < frame.items.size(); ++i) {
    const scene::FrameItem& it = frame.items[i];
    const raster::DrawCall& d = draws[i];
    for (size_t k = 0; k < raster::kMaxClipPlanes; ++k)
      if (d.clipPlaneMask & (1u << k)) {
        const glm::dvec4& eye = d.clipPlanes[k];
        planesJson.push_back({{"mesh", it.name}, {"eye_plane", {eye.x, eye.y, eye.z, eye.w}}});
      }
    const uint64_t n = it.mesh->triangles();
    meshesJson.push_back({{"name", it.name},
                          {"primitive_ids", {it.primitiveBase, it.primitiveBase + n - 1}},
                          {"world_from_object", jsonRows(it.worldFromObject)},
                          {"clip_from_object", jsonRows(d.clipFromObject)}});
  }

  raster::Framebuffer fb(width, height);
  fb.clear(raster::packRgba8(0, 0, 0, 255));
  raster::Rasterizer rasterizer({.isa = req.frame.isa, .threads = req.frame.threads});
  const raster::FrameStats stats = rasterizer.draw(fb, draws);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<uint8_t> color = raster::resolveColor(fb);
  const std::vector<float> depth = raster::resolveDepth(fb);
  const std::vector<uint32_t> prim = raster::resolvePrimitive(fb);
  const double resolveMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  ordered_json j;
  j["site"] = sp.site.file;
  j["scene"] = frame.sceneFile;
  j["size"] = {width, height};
  j["isa"] = std::string(raster::toString(stats.isa));
  j["threads"] = stats.threads;
  j["keystone_mode"] = std::string(projection::toString(sp.keystone.mode));
  j["meshes"] = meshesJson;
  j["clip_planes"] = planesJson;
  j["triangles"] = {{"submitted", stats.submitted},
                    {"after_clipping", stats.afterClip},
                    {"after_culling", stats.afterCull},
                    {"needed_clipping", stats.clipped}};
  j["fragments"] = stats.pixelsShaded;
  j["primitive_none"] = raster::kNoPrimitive;
  j["ms"] = {{"vertex", stats.ms.vertex},
             {"clip_setup_bin", stats.ms.clipSetupBin},
             {"rasterize_depth_shade", stats.ms.rasterize},
             {"resolve", resolveMs},
             {"total", stats.ms.total() + resolveMs}};

  // The stereo pair: the same frame for each eye (the site's eye moved half the separation).
  std::vector<std::pair<std::string, std::vector<uint8_t>>> eyes;
  if (req.stereo) {
    const std::array<glm::dvec3, 2> e = projection::stereoEyes(sp.site);
    ordered_json stereo;
    stereo["eye_separation"] = sp.site.eyeSeparation;
    for (int k = 0; k < 2; ++k) {
      projection::Site s = sp.site;
      s.viewing.eye = e[k];
      const scene::FrameSpec eyeFrame = scene::withSite(frame, s);
      raster::Framebuffer efb(width, height);
      rasterizer.draw(efb, scene::drawCalls(eyeFrame), raster::ClearValues{});
      const std::string name = k == 0 ? "left" : "right";
      eyes.emplace_back("color_" + name + ".png", raster::resolveColor(efb));
      stereo[name + "_eye"] = {e[k].x, e[k].y, e[k].z};
      stereo[name + "_clip_from_world"] = jsonRows(eyeFrame.site.clipFromWorld);
    }
    j["stereo"] = stereo;
  }

  Outputs out(req.outDir);
  try {
    for (const auto& [name, rgba] : eyes)
      scene::writeRgba8(out.temp(name), width, height, rgba);
    scene::writeRgba8(out.temp("color.png"), width, height, color);
    scene::writeFloat(out.temp("depth.exr"), width, height, depth);
    scene::writeUint32(out.temp("prim.exr"), width, height, prim);
    std::ofstream(out.temp("frame.json")) << j.dump(2) << "\n";
    out.commit();
  } catch (const projection::InputError&) {
    throw;
  } catch (const std::exception& e) { // an image library's error: the directory is at fault
    throw projection::InputError(req.outDir, 0, "", e.what());
  }
  RenderResult r;
  r.outDir = req.outDir;
  if (frame.lod) {
    const scene::LodChoice& c = *frame.lod;
    std::string tried;
    for (const scene::LodTiming& l : c.levels)
      tried += fmt::format(" {}:{:.2f}", l.triangles, l.ms);
    r.summary = fmt::format("rtb render: adaptive detail for {:g} Hz (within {:.2f} ms), levels "
                            "tried (linen triangles: ms):{}; chose {} ({:.2f} ms){}\n",
                            c.targetFps, c.budgetMs, tried, c.levels[c.chosen].triangles,
                            c.levels[c.chosen].ms, c.met ? "" : ", the smallest: none meets it");
  }
  r.summary += fmt::format("rtb render: {} triangles, {} fragments, {}x{} on {} with {} threads in "
                           "{:.2f} ms; wrote {}/color.png, depth.exr, prim.exr, frame.json{}",
                           stats.submitted, stats.pixelsShaded, width, height,
                           raster::toString(stats.isa), stats.threads, stats.ms.total(), req.outDir,
                           req.stereo ? ", color_left.png, color_right.png" : "");
  return r;
}

} // namespace rtb
