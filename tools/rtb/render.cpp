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
#include <scene/mesh.h>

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
  const projection::Site site =
      req.site.empty() ? projection::defaultSite() : projection::loadSite(req.site);
  const projection::SiteProjection sp = projection::projectSite(site);
  const scene::Mesh mesh = req.mesh.empty() ? scene::icosphere(5) : scene::loadMesh(req.mesh);
  int width = req.width, height = req.height;
  if (width == 0) {
    width = sp.projector ? sp.projector->parameters().resolution.x : 1024;
    height = sp.projector ? sp.projector->parameters().resolution.y : 768;
  }

  const glm::dmat4 worldFromObject = scene::placeOnWindow(mesh, sp.viewing);
  const glm::dmat4 clipFromObject = sp.clipFromWorld * worldFromObject;
  raster::DrawCall draw;
  draw.positions = mesh.positions;
  draw.normals = mesh.normals;
  draw.indices = mesh.indices;
  draw.clipFromObject = clipFromObject;
  draw.eyeFromObject = sp.viewing.viewFromWorld * worldFromObject;
  draw.state.shading = raster::Shading::Lambert;
  draw.state.color = glm::vec4(0.87f, 0.80f, 0.68f, 1.0f); // bone
  // A light above the table, towards the viewer's side; objects are not rotated, so
  // the world direction is also the object-space one.
  draw.state.lightDirection =
      glm::vec3(glm::normalize(0.2 * sp.viewing.h - 0.4 * sp.viewing.u + sp.viewing.n));

  // The window itself (the table top), drawn first as a dark background that writes no
  // depth, so that the pre-warped outline of the window shows and everything seen
  // through the window covers it.
  const projection::Viewing& v = sp.viewing;
  const glm::dvec3 below = -0.001 * v.n;
  const std::vector<glm::vec3> windowQuad = {glm::vec3(v.C1 + below), glm::vec3(v.C2 + below),
                                             glm::vec3(v.C2 + v.C3 - v.C1 + below),
                                             glm::vec3(v.C3 + below)};
  const std::vector<uint32_t> windowIndices = {0, 1, 2, 0, 2, 3};
  raster::DrawCall table;
  table.positions = windowQuad;
  table.indices = windowIndices;
  table.clipFromObject = sp.clipFromWorld;
  table.eyeFromObject = sp.viewing.viewFromWorld;
  table.state.color = glm::vec4(0.22f, 0.24f, 0.28f, 1.0f);
  table.state.depthWrite = false;
  table.primitiveBase = static_cast<uint32_t>(mesh.triangles());
  const raster::DrawCall draws[2] = {table, draw};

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
  j["mesh"] = req.mesh.empty() ? "built-in: icosphere(5)" : req.mesh;
  j["size"] = {width, height};
  j["isa"] = std::string(raster::toString(stats.isa));
  j["threads"] = stats.threads;
  j["keystone_mode"] = std::string(projection::toString(sp.keystone.mode));
  j["meshes"] = ordered_json::array(
      {{{"name", j["mesh"]},
        {"primitive_ids", {0, mesh.triangles() - 1}},
        {"world_from_object", rows(worldFromObject)},
        {"clip_from_object", rows(clipFromObject)}},
       {{"name", "window (the table top: background, 1 mm under the window plane, no depth write)"},
        {"primitive_ids", {mesh.triangles(), mesh.triangles() + 1}},
        {"world_from_object", rows(glm::dmat4(1.0))},
        {"clip_from_object", rows(sp.clipFromWorld)}}});
  j["clip_planes"] = ordered_json::array();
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
