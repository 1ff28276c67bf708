#include <chrono>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <rtb/render.h>

#include <projection/errors.h>
#include <projection/site.h>
#include <raster/pipeline.h>
#include <raster/resolve.h>
#include <scene/image_io.h>
#include <scene/instance.h>
#include <scene/mesh.h>
#include <scene/phantom.h>
#include <scene/scene_file.h>

namespace rtb {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

ordered_json rows(const glm::dmat4& m) {
  ordered_json j = ordered_json::array();
  for (int r = 0; r < 4; ++r)
    j.push_back({m[0][r], m[1][r], m[2][r], m[3][r]});
  return j;
}

// Writes every output under a temporary name first and renames them all at the end,
// so that a failure leaves nothing behind.
class Outputs {
public:
  explicit Outputs(fs::path dir) : dir_(std::move(dir)) {}
  ~Outputs() {
    std::error_code ec;
    for (const auto& [tmp, final] : files_)
      fs::remove(tmp, ec);
  }
  std::string temp(const std::string& name) {
    const fs::path tmp = dir_ / (".rtb-tmp-" + name);
    files_.emplace_back(tmp, dir_ / name);
    return tmp.string();
  }
  void commit() {
    for (const auto& [tmp, final] : files_)
      fs::rename(tmp, final);
    files_.clear();
  }

private:
  fs::path dir_;
  std::vector<std::pair<fs::path, fs::path>> files_;
};

} // namespace

RenderResult runRender(const RenderRequest& req) {
  // Everything that can be wrong with the input is found before anything is written.
  scene::Scene sc = !req.scene.empty()  ? scene::loadScene(req.scene)
                    : !req.mesh.empty() ? scene::meshScene(req.mesh)
                                        : scene::defaultScene();
  if (req.phantomTriangles > 0)
    sc.phantomTriangles = req.phantomTriangles;
  const std::string siteFile = !req.site.empty() ? req.site : sc.resolve(sc.site);
  const projection::Site site =
      siteFile.empty() ? projection::defaultSite() : projection::loadSite(siteFile);
  const projection::SiteProjection sp = projection::projectSite(site);
  const projection::Viewing& v = sp.viewing;
  const scene::SceneInstance inst = scene::instantiate(sc, v);
  int width = req.width, height = req.height;
  if (width == 0) {
    width = sp.projector ? sp.projector->parameters().resolution.x : 1024;
    height = sp.projector ? sp.projector->parameters().resolution.y : 768;
  }

  // The window itself (the table top), drawn first as a dark background that writes no
  // depth, so that the pre-warped outline of the window shows and everything seen
  // through the window covers it; 1 mm under its plane.
  const glm::dvec3 below = -0.001 * v.n;
  scene::Mesh table;
  table.positions = {glm::vec3(v.C1 + below), glm::vec3(v.C2 + below),
                     glm::vec3(v.C2 + v.C3 - v.C1 + below), glm::vec3(v.C3 + below)};
  table.indices = {0, 1, 2, 0, 2, 3};
  std::vector<scene::DrawItem> items;
  items.push_back({"window (the table top: background, no depth write)",
                   &table,
                   nullptr,
                   glm::dmat4(1.0),
                   glm::vec4(0.22f, 0.24f, 0.28f, 1.0f),
                   false,
                   {}});
  items.insert(items.end(), inst.items.begin(), inst.items.end());
  const std::vector<uint32_t> woven = scene::wovenTexture();
  const raster::Texture linenTexture = raster::Texture::fromRgba8(256, 256, woven, true);

  // A light above the table, towards the viewer's side, in world space.
  const glm::dvec3 lightWorld = glm::normalize(0.2 * v.h - 0.4 * v.u + v.n);
  std::vector<raster::DrawCall> draws;
  ordered_json meshesJson = ordered_json::array();
  ordered_json planesJson = ordered_json::array();
  uint32_t base = 0;
  for (const scene::DrawItem& it : items) {
    const bool background = &it == &items.front();
    raster::DrawCall d;
    d.positions = it.mesh->positions;
    d.normals = it.mesh->normals;
    d.indices = it.mesh->indices;
    if (it.uvs)
      d.uvs = *it.uvs;
    d.clipFromObject = sp.clipFromWorld * it.worldFromObject;
    d.eyeFromObject = v.viewFromWorld * it.worldFromObject;
    // The planes are the object's: given under its modelview, GL style.
    for (size_t k = 0; k < it.planes.size() && k < raster::kMaxClipPlanes; ++k) {
      const glm::dvec4 eye = raster::specifyClipPlane(it.planes[k], d.eyeFromObject);
      d.clipPlanes[k] = eye;
      d.clipPlaneMask |= 1u << k;
      planesJson.push_back({{"mesh", it.name}, {"eye_plane", {eye.x, eye.y, eye.z, eye.w}}});
    }
    d.state.shading = background ? raster::Shading::Flat
                      : it.woven ? raster::Shading::Textured
                                 : raster::Shading::Lambert;
    d.state.color = it.color;
    d.state.depthWrite = !background;
    d.state.texture = &linenTexture;
    // Objects are only translated, rotated about n and uniformly scaled: the light's
    // object-space direction is the inverse rotation of the world one.
    d.state.lightDirection =
        glm::vec3(glm::normalize(glm::transpose(glm::dmat3(it.worldFromObject)) * lightWorld));
    d.primitiveBase = base;
    const uint64_t n = it.mesh->triangles();
    meshesJson.push_back({{"name", it.name},
                          {"primitive_ids", {base, base + n - 1}},
                          {"world_from_object", rows(it.worldFromObject)},
                          {"clip_from_object", rows(d.clipFromObject)}});
    base += static_cast<uint32_t>(n);
    draws.push_back(d);
  }

  raster::Framebuffer fb(width, height);
  fb.clear(raster::packRgba8(0, 0, 0, 255));
  raster::Rasterizer rasterizer({.isa = req.isa, .threads = req.threads});
  const raster::FrameStats stats = rasterizer.draw(fb, draws);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<uint8_t> color = raster::resolveColor(fb);
  const std::vector<float> depth = raster::resolveDepth(fb);
  const std::vector<uint32_t> prim = raster::resolvePrimitive(fb);
  const double resolveMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  ordered_json j;
  j["site"] = site.file;
  j["scene"] = sc.file;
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
             {"clip", stats.ms.clip},
             {"setup", stats.ms.setup},
             {"bin", stats.ms.bin},
             {"rasterize_depth_shade", stats.ms.rasterize},
             {"resolve", resolveMs},
             {"total", stats.ms.total() + resolveMs}};

  std::error_code ec;
  fs::create_directories(req.outDir, ec);
  if (ec || !fs::is_directory(req.outDir))
    throw projection::InputError(req.outDir, 0, "", "cannot create the output directory");
  Outputs out(req.outDir);
  try {
    scene::writeRgba8(out.temp("color.png"), width, height, color);
    scene::writeFloat(out.temp("depth.exr"), width, height, depth);
    scene::writeUint32(out.temp("prim.exr"), width, height, prim);
    std::ofstream(out.temp("frame.json")) << j.dump(2) << "\n";
    out.commit();
  } catch (const std::exception& e) {
    throw projection::InputError(req.outDir, 0, "", e.what());
  }
  RenderResult r;
  r.outDir = req.outDir;
  r.summary = fmt::format("rtb render: {} triangles, {} fragments, {}x{} on {} with {} threads in "
                          "{:.2f} ms; wrote {}/color.png, depth.exr, prim.exr, frame.json",
                          stats.submitted, stats.pixelsShaded, width, height,
                          raster::toString(stats.isa), stats.threads, stats.ms.total(), req.outDir);
  return r;
}

} // namespace rtb
