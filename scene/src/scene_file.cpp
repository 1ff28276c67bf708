#include <filesystem>
#include <sstream>
#include <utility>

#include <fmt/format.h>

#include <projection/errors.h>
#include <scene/scene_file.h>

namespace scene {
namespace {

using projection::InputError;
using projection::TomlFields;

constexpr std::string_view kMaterials[] = {"bone", "ribs", "dried_skin", "linen", "liver", "heart"};

} // namespace

std::optional<Material> materialNamed(std::string_view name) {
  // Each named material is that of a phantom object.
  static constexpr std::pair<std::string_view, PhantomObject> kNamed[] = {
      {"bone", PhantomObject::Skull},      {"ribs", PhantomObject::Chest},
      {"dried_skin", PhantomObject::Skin}, {"linen", PhantomObject::Linen},
      {"liver", PhantomObject::Liver},     {"heart", PhantomObject::Heart}};
  for (const auto& [n, o] : kNamed)
    if (n == name)
      return phantomObjects()[static_cast<size_t>(o)].material;
  return std::nullopt;
}

bool Scene::sameContent(const Scene& o) const {
  return site == o.site && turntableDeg == o.turntableDeg && lateral == o.lateral &&
         phantomTriangles == o.phantomTriangles && lodTriangles == o.lodTriangles &&
         targetFps == o.targetFps && popup == o.popup && popupT == o.popupT && meshes == o.meshes;
}

std::string Scene::resolve(const std::string& path) const {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute() || file.empty() || file.front() == '<')
    return path;
  return (fs::path(file).parent_path() / path).string();
}

Scene defaultScene() {
  Scene s;
  s.file = "<built-in default scene>";
  for (const PhantomObjectInfo& o : phantomObjects()) {
    SceneMesh m;
    m.phantom = o.object;
    if (o.object == PhantomObject::Linen)
      m.peel = 0.5;
    s.meshes.push_back(m);
  }
  return s;
}

Scene meshScene(const std::string& meshFile) {
  Scene s;
  s.file = "<command line>";
  SceneMesh m;
  m.file = meshFile;
  s.meshes.push_back(m);
  return s;
}

Scene parseScene(std::string_view text, const std::string& file) {
  Scene s;
  s.file = file;
  const toml::table root = projection::parseToml(text, file);
  TomlFields top(file, s.lines, root, "");
  top.allowOnly({"site", "turntable_deg", "lateral", "phantom_triangles", "lod_triangles",
                 "target_fps", "popup", "mesh"});
  s.site = top.optionalString("site").value_or("");
  s.turntableDeg = top.numberIn("turntable_deg", -3600.0, 3600.0, 0.0);
  s.lateral = top.numberIn("lateral", 0.0, 1.0, 0.0);
  s.phantomTriangles = static_cast<uint64_t>(
      top.optionalInteger("phantom_triangles", kMinPhantomTriangles, kMaxPhantomTriangles)
          .value_or(kPaperTriangles));
  s.lodTriangles = static_cast<uint64_t>(
      top.optionalInteger("lod_triangles", 4, kMaxSceneTriangles).value_or(0));
  s.targetFps = top.numberIn("target_fps", 0.0, kMaxTargetFps, 0.0);
  if (const toml::node* fps = top.find("target_fps", false)) {
    if (!(s.targetFps > 0.0))
      top.fail(*fps, "target_fps", "must be above 0 (frames per second)");
    if (s.lodTriangles > 0)
      top.fail(*fps, "target_fps", "lod_triangles fixes the count: give one of the two");
  }
  if (const toml::table* pt = top.table("popup", false)) {
    TomlFields popup(file, s.lines, *pt, "popup");
    popup.allowOnly({"object", "t"});
    const std::string name = popup.optionalString("object").value_or("");
    s.popup = parsePhantomObject(name);
    if (!s.popup)
      popup.fail(pt->get("object") ? *pt->get("object") : *pt, "popup.object",
                 fmt::format("unknown phantom object \"{}\" (expected one of: {})", name,
                             phantomObjectNames()));
    s.popupT = popup.numberIn("t", 0.0, 1.0, 0.0);
  }
  const toml::node* meshes = top.find("mesh", true);
  const toml::array* list = meshes->as_array();
  if (list == nullptr || list->empty() || !list->is_array_of_tables())
    top.fail(*meshes, "mesh", "must be one or more [[mesh]] tables");
  if (list->size() > kMaxSceneMeshes)
    top.fail(*meshes, "mesh",
             fmt::format("at most {} [[mesh]] tables (got {})", kMaxSceneMeshes, list->size()));
  for (size_t i = 0; i < list->size(); ++i) {
    const toml::table& t = *list->get(i)->as_table();
    TomlFields m(file, s.lines, t, fmt::format("mesh[{}]", i));
    m.allowOnly({"phantom", "file", "material", "color", "texture", "peel", "translate", "scale"});
    SceneMesh sm;
    const auto phantom = m.optionalString("phantom");
    const auto meshFile = m.optionalString("file");
    if (phantom.has_value() == meshFile.has_value())
      m.fail(t, m.field("phantom"), "give exactly one of phantom and file");
    if (phantom) {
      sm.phantom = parsePhantomObject(*phantom);
      if (!sm.phantom)
        m.fail(*t.get("phantom"), m.field("phantom"),
               fmt::format("unknown phantom object \"{}\" (expected one of: {})", *phantom,
                           phantomObjectNames()));
    } else {
      sm.file = *meshFile;
      if (sm.file.empty())
        m.fail(*t.get("file"), m.field("file"), "must not be empty");
    }
    sm.material = m.optionalString("material").value_or("");
    if (!sm.material.empty() && !materialNamed(sm.material)) {
      std::string names;
      for (std::string_view n : kMaterials)
        names.append(names.empty() ? "" : ", ").append(n);
      m.fail(*t.get("material"), m.field("material"),
             fmt::format("unknown material \"{}\" (expected one of: {})", sm.material, names));
    }
    sm.color = m.optionalVec3("color");
    if (sm.color && (glm::any(glm::lessThan(*sm.color, glm::dvec3(0.0))) ||
                     glm::any(glm::greaterThan(*sm.color, glm::dvec3(1.0)))))
      m.fail(*t.get("color"), m.field("color"), "components must be within [0, 1]");
    if (sm.color && !sm.material.empty())
      m.fail(*t.get("color"), m.field("color"), "give a material or a colour, not both");
    sm.texture = m.optionalString("texture").value_or("");
    if (!sm.texture.empty() && sm.texture != "woven" && sm.texture != "none")
      m.fail(*t.get("texture"), m.field("texture"),
             fmt::format("unknown texture \"{}\" (expected woven or none)", sm.texture));
    sm.peel = m.numberIn("peel", 0.0, 1.0, 0.0);
    sm.translate = m.optionalVec3("translate").value_or(glm::dvec3(0.0));
    sm.scale = m.numberIn("scale", 1e-6, 1e6, 1.0);
    s.meshes.push_back(sm);
  }
  return s;
}

Scene loadScene(const std::string& path) {
  return parseScene(projection::readTextFile(path, "scene file"), path);
}

namespace {

// s as a TOML basic string: quoted, with its quotes, backslashes and control characters escaped,
// so that any string the parser accepted reads back the same.
std::string tomlString(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == 0x7F) {
      out += fmt::format("\\u{:04X}", c);
    } else {
      out += ch;
    }
  }
  return out + '"';
}

} // namespace

std::string writeScene(const Scene& s) {
  std::ostringstream o;
  auto num = [](double v) { return fmt::format("{:.17g}", v); };
  auto vec = [&](const glm::dvec3& v) {
    return fmt::format("[{}, {}, {}]", num(v.x), num(v.y), num(v.z));
  };
  o << "# rtb scene\n";
  if (!s.site.empty())
    o << "site = " << tomlString(s.site) << "\n";
  o << "turntable_deg = " << num(s.turntableDeg) << "\n";
  o << "lateral = " << num(s.lateral) << "\n";
  o << "phantom_triangles = " << s.phantomTriangles << "\n";
  if (s.lodTriangles > 0)
    o << "lod_triangles = " << s.lodTriangles << "\n";
  if (s.targetFps > 0.0)
    o << "target_fps = " << num(s.targetFps) << "\n";
  if (s.popup) {
    o << "\n[popup]\nobject = " << tomlString(phantomObjects()[static_cast<size_t>(*s.popup)].name)
      << "\n";
    o << "t = " << num(s.popupT) << "\n";
  }
  for (const SceneMesh& m : s.meshes) {
    o << "\n[[mesh]]\n";
    if (m.phantom)
      o << "phantom = " << tomlString(phantomObjects()[static_cast<size_t>(*m.phantom)].name)
        << "\n";
    else
      o << "file = " << tomlString(m.file) << "\n";
    if (!m.material.empty())
      o << "material = " << tomlString(m.material) << "\n";
    if (m.color)
      o << "color = " << vec(*m.color) << "\n";
    if (!m.texture.empty())
      o << "texture = " << tomlString(m.texture) << "\n";
    o << "peel = " << num(m.peel) << "\n";
    o << "translate = " << vec(m.translate) << "\n";
    o << "scale = " << num(m.scale) << "\n";
  }
  return o.str();
}

} // namespace scene
