#include <limits>
#include <map>

#include <fmt/format.h>

#include <projection/errors.h>
#include <scene/instance.h>

namespace scene {

glm::dmat4 turntable(const projection::Viewing& w, double degrees) {
  const double a = glm::radians(degrees);
  const glm::dvec3 h2 = std::cos(a) * w.h + std::sin(a) * w.u;
  const glm::dvec3 u2 = -std::sin(a) * w.h + std::cos(a) * w.u;
  const glm::dmat3 R = glm::dmat3(h2, u2, w.n) * glm::transpose(glm::dmat3(w.h, w.u, w.n));
  glm::dmat4 m(R);
  m[3] = glm::dvec4(w.C - R * w.C, 1.0);
  return m;
}

PhantomPose poseOf(const Scene& scene) {
  PhantomPose pose;
  pose.lateral = scene.lateral;
  pose.turntableDeg = scene.turntableDeg;
  pose.popup = scene.popup;
  pose.popupT = scene.popupT;
  for (const SceneMesh& m : scene.meshes)
    if (m.phantom)
      pose.peel[static_cast<size_t>(*m.phantom)] = m.peel;
  return pose;
}

namespace {

glm::dmat4 shiftOf(const SceneMesh& sm, const projection::Viewing& w) {
  glm::dmat4 t(1.0);
  t[3] = glm::dvec4(sm.translate.x * w.h + sm.translate.y * w.u + sm.translate.z * w.n, 1.0);
  return t;
}

} // namespace

Placement placeObject(const Phantom& phantom, const projection::Viewing& w, const SceneMesh& sm,
                      const PhantomPose& pose) {
  Placement p;
  const glm::dmat4 scale = glm::dmat4(glm::dmat3(sm.scale));
  const glm::dmat4 popup = pose.popup == sm.phantom
                               ? popupTransform(phantom, *sm.phantom, pose.popupT)
                               : glm::dmat4(1.0);
  const glm::dmat4 bodyFromObject = popup * scale;
  p.worldFromObject = shiftOf(sm, w) * placePhantom(phantom, w, pose.turntableDeg) * bodyFromObject;
  // Peel planes belong to the body, whatever moves the object within it.
  for (const glm::dvec4& plane : peelPlanes(phantom, *sm.phantom, pose))
    p.planes.push_back(plane * bodyFromObject);
  return p;
}

SceneInstance instantiate(const Scene& scene, const projection::Viewing& w) {
  SceneInstance inst;
  auto fail = [&](size_t i, const std::string& key, const std::string& why) {
    const std::string field = fmt::format("mesh[{}].{}", i, key);
    throw projection::InputError(scene.file, scene.lines.count(field) ? scene.lines.at(field) : 0,
                                 field, why);
  };
  bool needPhantom = false;
  for (const SceneMesh& m : scene.meshes)
    needPhantom = needPhantom || m.phantom.has_value();
  // The phantom's share of the bound, before it is built (the exact count is checked below).
  uint64_t phantomDrawn = 0;
  for (size_t i = 0; i < scene.meshes.size(); ++i)
    if (const auto o = scene.meshes[i].phantom) {
      phantomDrawn += scene.phantomTriangles *
                      phantomObjects()[static_cast<size_t>(*o)].paperTriangles / kPaperTriangles;
      if (phantomDrawn > kMaxSceneTriangles)
        fail(i, "phantom",
             fmt::format("the scene draws more than {} triangles in all (about {} of the phantom "
                         "of {} triangles with this mesh)",
                         kMaxSceneTriangles, phantomDrawn, scene.phantomTriangles));
    }
  if (needPhantom)
    inst.phantom = std::make_unique<Phantom>(makePhantom(scene.phantomTriangles));
  if (scene.lodTriangles > 0) {
    const std::string key = "lod_triangles";
    auto bad = [&](const std::string& why) {
      throw projection::InputError(scene.file, scene.lines.count(key) ? scene.lines.at(key) : 0,
                                   key, why);
    };
    if (!inst.phantom)
      bad("the level of detail is the phantom's linen, and the scene has no phantom object");
    const Mesh& linen = (*inst.phantom)[PhantomObject::Linen];
    if (scene.lodTriangles > linen.triangles())
      bad(fmt::format("{} is above the full linen's {} triangles (phantom_triangles = {})",
                      scene.lodTriangles, linen.triangles(), scene.phantomTriangles));
    if (scene.lodTriangles < linen.triangles())
      inst.outerLayer = std::make_unique<TexturedMesh>(reprojectedTexture(
          meshAtLevel(linen, inst.phantom->linenChain, scene.lodTriangles), photoCameras()));
  }
  const glm::dmat4 turn = turntable(w, scene.turntableDeg);
  const PhantomPose pose = poseOf(scene);

  std::map<std::string, const Mesh*> loaded; // a file named twice is read once
  uint64_t drawn = 0;
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const SceneMesh& sm = scene.meshes[i];
    DrawItem item;
    const glm::dmat4 scale = glm::dmat4(glm::dmat3(sm.scale));
    const glm::dmat4 shift = shiftOf(sm, w);
    Material material = materialNamed("bone").value();
    if (sm.phantom) {
      const PhantomObjectInfo& info = phantomObjects()[static_cast<size_t>(*sm.phantom)];
      item.name = std::string(info.name);
      item.mesh = &(*inst.phantom)[*sm.phantom];
      material = info.material;
      Placement placed = placeObject(*inst.phantom, w, sm, pose);
      item.worldFromObject = placed.worldFromObject;
      item.planes = std::move(placed.planes);
      if (*sm.phantom == PhantomObject::Linen) { // drawn with the photographs
        const TexturedMesh& tm = inst.outerLayer ? *inst.outerLayer : inst.phantom->linenTextured;
        item.mesh = &tm.mesh;
        item.uvs = &tm.uvs;
      }
    } else {
      item.name = sm.file;
      const std::string path = scene.resolve(sm.file);
      auto file = loaded.find(path);
      if (file == loaded.end()) {
        inst.files.push_back(std::make_unique<Mesh>(loadMesh(path)));
        file = loaded.emplace(path, inst.files.back().get()).first;
      }
      item.mesh = file->second;
      item.worldFromObject = shift * turn * placeOnWindow(*item.mesh, w) * scale;
      if (sm.peel > 0.0) { // the transversal plane on the mesh's own y extent
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const glm::vec3& p : item.mesh->positions) {
          lo = std::min(lo, double(p.y));
          hi = std::max(hi, double(p.y));
        }
        item.planes.push_back(glm::dvec4(0.0, 1.0, 0.0, -(lo + sm.peel * (hi - lo))) * scale);
      }
    }
    drawn += item.mesh->triangles();
    if (drawn > kMaxSceneTriangles) {
      const std::string why =
          fmt::format("the scene draws more than {} triangles in all ({} with this mesh)",
                      kMaxSceneTriangles, drawn);
      if (!scene.file.empty() && scene.file.front() == '<') // a mesh from the command line
        throw projection::InputError(sm.file, 0, "", why);
      fail(i, sm.phantom ? "phantom" : "file", why);
    }
    if (!sm.material.empty())
      material = materialNamed(sm.material).value();
    item.color = sm.color ? glm::vec4(glm::vec3(*sm.color), 1.0f) : material.color;
    item.woven = sm.texture.empty() ? material.woven && !sm.color : sm.texture == "woven";
    if (item.woven && item.uvs == nullptr) {
      if (sm.texture == "woven")
        fail(i, "texture",
             "the woven texture needs texture coordinates; only the phantom's linen has them");
      item.woven = false; // a woven material on a mesh without coordinates: its colour only
    }
    inst.items.push_back(std::move(item));
  }
  return inst;
}

} // namespace scene
