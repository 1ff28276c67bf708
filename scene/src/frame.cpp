#include <algorithm>
#include <chrono>
#include <stdexcept>

#include <raster/framebuffer.h>
#include <scene/frame.h>

namespace scene {

uint32_t FrameSpec::primitives() const {
  uint64_t n = 0;
  for (const FrameItem& it : items)
    n += it.mesh->triangles();
  return static_cast<uint32_t>(n);
}

const FrameItem* FrameSpec::itemOf(uint32_t prim) const {
  for (const FrameItem& it : items)
    if (prim >= it.primitiveBase && prim - it.primitiveBase < it.mesh->triangles())
      return &it;
  return nullptr;
}

namespace {

// The light and the per-object light directions: a light above the table, towards the
// viewer's side. Objects are only translated, rotated about n and uniformly scaled, so
// the object-space direction is the inverse rotation of the world one.
void light(FrameSpec& f) {
  const projection::Viewing& v = f.site.viewing;
  f.lightWorld = glm::normalize(0.2 * v.h - 0.4 * v.u + v.n);
  for (FrameItem& it : f.items)
    it.lightObject = glm::normalize(glm::transpose(glm::dmat3(it.worldFromObject)) * f.lightWorld);
}

void renumber(FrameSpec& f) {
  uint32_t base = 0;
  for (FrameItem& it : f.items) {
    it.primitiveBase = base;
    base += static_cast<uint32_t>(it.mesh->triangles());
  }
}

} // namespace

void addMesh(FrameSpec& f, Mesh mesh, std::string name, glm::vec4 color) {
  auto m = std::make_shared<const Mesh>(std::move(mesh));
  FrameItem it;
  it.name = std::move(name);
  it.mesh = m.get();
  it.worldFromObject = placeOnWindow(*m, f.site.viewing);
  it.color = color;
  it.shading = raster::Shading::Lambert;
  f.owned.push_back(m);
  f.items.push_back(std::move(it));
  renumber(f);
  light(f);
}

void applyPose(FrameSpec& f, const Scene& sc, const PhantomPose& pose) {
  const Phantom* ph = f.instance ? f.instance->phantom.get() : nullptr;
  if (f.items.size() < sc.meshes.size() + 1)
    throw std::invalid_argument("scene::applyPose: the frame has fewer items than the scene");
  for (size_t i = 0; i < sc.meshes.size(); ++i) {
    const SceneMesh& sm = sc.meshes[i];
    if (!sm.phantom)
      continue;
    FrameItem& it = f.items[i + 1]; // after the table top
    if (!ph || it.name != phantomObjects()[static_cast<size_t>(*sm.phantom)].name)
      throw std::invalid_argument("scene::applyPose: the frame is not of this scene");
    Placement placed = placeObject(*ph, f.site.viewing, sm, pose);
    it.worldFromObject = placed.worldFromObject;
    it.planes = std::move(placed.planes);
  }
  light(f);
}

void texturizeAll(FrameSpec& f) {
  for (FrameItem& it : f.items) {
    if (it.background)
      continue;
    if (!it.uvs) {
      const Bounds b = boundsOf(*it.mesh);
      auto uv = std::make_shared<std::vector<glm::vec2>>();
      for (const glm::vec3& p : it.mesh->positions)
        uv->emplace_back(4.0 * (p.x - b.lo.x) / std::max(b.hi.x - b.lo.x, 1e-12),
                         4.0 * (p.y - b.lo.y) / std::max(b.hi.y - b.lo.y, 1e-12));
      it.uvs = uv.get();
      f.owned.push_back(uv);
    }
    it.shading = raster::Shading::Textured;
  }
}

FrameSpec describeFrame(const Scene& sc, const projection::Site& site, int width, int height) {
  FrameSpec f;
  f.site = projection::projectSite(site);
  f.sceneFile = sc.file;
  const projection::Viewing& v = f.site.viewing;
  f.instance = std::make_shared<const SceneInstance>(instantiate(sc, v));
  f.width = width, f.height = height;
  if (f.width == 0) {
    f.width = f.site.projector ? f.site.projector->parameters().resolution.x : 1024;
    f.height = f.site.projector ? f.site.projector->parameters().resolution.y : 768;
  }

  // The window itself (the table top), 1 mm under its plane, so that the pre-warped
  // outline of the window shows and everything seen through the window covers it.
  const glm::dvec3 below = -0.001 * v.n;
  auto table = std::make_shared<Mesh>();
  table->positions = {glm::vec3(v.C1 + below), glm::vec3(v.C2 + below),
                      glm::vec3(v.C2 + v.C3 - v.C1 + below), glm::vec3(v.C3 + below)};
  table->indices = {0, 1, 2, 0, 2, 3};
  f.table = table;
  // The linen's texture: the phantom's photographs (the woven texture where there is no
  // phantom: the benchmark's textured meshes).
  const Phantom* ph = f.instance->phantom.get();
  f.texture = std::make_shared<const raster::Texture>(
      ph ? raster::Texture::fromRgba8(kCompositeSize, kCompositeSize, ph->photographs, true)
         : raster::Texture::fromRgba8(256, 256, wovenTexture(), true));

  FrameItem top;
  top.name = "window (the table top: background, no depth write)";
  top.mesh = f.table.get();
  top.color = glm::vec4(0.22f, 0.24f, 0.28f, 1.0f);
  top.shading = raster::Shading::Flat;
  top.background = true;
  f.items.push_back(top);
  for (const DrawItem& d : f.instance->items) {
    FrameItem it;
    it.name = d.name;
    it.mesh = d.mesh;
    it.uvs = d.uvs;
    it.worldFromObject = d.worldFromObject;
    it.color = d.color;
    it.shading = d.woven ? raster::Shading::Textured : raster::Shading::Lambert;
    it.planes = d.planes;
    f.items.push_back(std::move(it));
  }
  renumber(f);
  light(f);
  return f;
}

FrameSpec withSite(const FrameSpec& frame, const projection::Site& site) {
  FrameSpec f = frame;
  f.site = projection::projectSite(site);
  const projection::Viewing &a = frame.site.viewing, &b = f.site.viewing;
  if (a.C != b.C || a.n != b.n || a.u != b.u || a.width != b.width || a.height != b.height)
    throw std::invalid_argument("scene::withSite: the site has another window");
  light(f);
  return f;
}

namespace {

FrameItem* linenItem(FrameSpec& f) {
  const Phantom* ph = f.instance ? f.instance->phantom.get() : nullptr;
  if (!ph)
    return nullptr;
  const std::string_view name = phantomObjects()[size_t(PhantomObject::Linen)].name;
  for (FrameItem& it : f.items)
    if (it.name == name && it.uvs)
      return &it;
  return nullptr;
}

} // namespace

uint64_t outerLayerTriangles(const FrameSpec& f) {
  FrameItem* it = linenItem(const_cast<FrameSpec&>(f));
  return it ? it->mesh->triangles() : 0;
}

void setOuterLayer(FrameSpec& f, uint64_t triangles) {
  FrameItem* it = linenItem(f);
  if (!it)
    throw std::invalid_argument("scene::setOuterLayer: the frame has no phantom linen");
  const Phantom& ph = *f.instance->phantom;
  const Mesh& linen = ph[PhantomObject::Linen];
  if (triangles > linen.triangles())
    throw std::invalid_argument("scene::setOuterLayer: more triangles than the full linen");
  if (triangles == linen.triangles()) {
    it->mesh = &ph.linenTextured.mesh;
    it->uvs = &ph.linenTextured.uvs;
  } else {
    auto tm = std::make_shared<const TexturedMesh>(
        reprojectedTexture(meshAtLevel(linen, ph.linenChain, triangles), photoCameras()));
    it->mesh = &tm->mesh;
    it->uvs = &tm->uvs;
    f.owned.push_back(tm);
  }
  renumber(f);
}

LodChoice adaptOuterLayer(FrameSpec& f, double targetFps, const raster::RasterOptions& options,
                          int frames) {
  FrameItem* it = linenItem(f);
  if (!it)
    throw std::invalid_argument("scene::adaptOuterLayer: the frame has no phantom linen");
  const Mesh& linen = (*f.instance->phantom)[PhantomObject::Linen];
  raster::Rasterizer rz(options);
  raster::Framebuffer fb(f.width, f.height);
  const raster::ClearValues clear{};
  std::vector<LodTiming> levels;
  for (uint64_t n : lodLadder(linen.triangles())) {
    setOuterLayer(f, n);
    const std::vector<raster::DrawCall> draws = drawCalls(f);
    rz.draw(fb, draws, clear); // warm-up
    std::vector<double> ms;
    for (int k = 0; k < std::max(1, frames); ++k) {
      const auto t = std::chrono::steady_clock::now();
      rz.draw(fb, draws, clear);
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count());
    }
    std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
    levels.push_back({outerLayerTriangles(f), ms[ms.size() / 2]});
  }
  LodChoice c = chooseLod(std::move(levels), targetFps);
  setOuterLayer(f, c.levels[c.chosen].triangles);
  f.lod = c;
  return c;
}

std::vector<raster::DrawCall> drawCalls(const FrameSpec& f) {
  const projection::SiteProjection& sp = f.site;
  std::vector<raster::DrawCall> draws;
  for (const FrameItem& it : f.items) {
    raster::DrawCall d;
    d.positions = it.mesh->positions;
    d.normals = it.mesh->normals;
    d.indices = it.mesh->indices;
    if (it.uvs)
      d.uvs = *it.uvs;
    d.clipFromObject = sp.clipFromWorld * it.worldFromObject;
    d.eyeFromObject = sp.viewing.viewFromWorld * it.worldFromObject;
    for (size_t k = 0; k < it.planes.size() && k < raster::kMaxClipPlanes; ++k) {
      d.clipPlanes[k] = raster::specifyClipPlane(it.planes[k], d.eyeFromObject);
      d.clipPlaneMask |= 1u << k;
    }
    d.state.shading = it.shading;
    d.state.color = it.color;
    d.state.depthWrite = !it.background && it.blend == raster::Blend::None;
    d.state.blend = it.blend;
    d.state.cullBackFaces = it.cullBackFaces;
    d.state.colorWrite = f.colorWrites;
    d.state.texture = f.texture.get();
    d.state.lightDirection = glm::vec3(it.lightObject);
    d.state.ambient = f.ambient;
    d.primitiveBase = it.primitiveBase;
    draws.push_back(d);
  }
  return draws;
}

} // namespace scene
