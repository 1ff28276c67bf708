// Scene files: the shipped default, the round trip, every bad input, and what a scene
// does to the drawing (turntable, pop-up, peeling, materials).
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include <projection/errors.h>
#include <projection/site.h>
#include <scene/frame.h>
#include <scene/instance.h>
#include <scene/scene_file.h>

using namespace scene;

TEST_CASE("scenes/default.toml is the built-in default scene", "[scene][scenefile]") {
  const Scene shipped = loadScene(std::string(RTB_SOURCE_DIR) + "/scenes/default.toml");
  REQUIRE(shipped.sameContent([] {
    Scene d = defaultScene();
    d.site = "../sites/gustavianum.toml"; // the file names the site the built-in one uses
    return d;
  }()));
  REQUIRE(shipped.meshes.size() == kPhantomObjects);
  REQUIRE(shipped.meshes.back().peel == 0.5);
  REQUIRE(std::filesystem::exists(shipped.resolve(shipped.site)));
}

TEST_CASE("scene files round trip through writeScene", "[scene][scenefile]") {
  Scene s;
  s.site = "sites/x.toml";
  s.turntableDeg = 33.25;
  s.lateral = 0.125;
  s.phantomTriangles = 4096;
  s.popup = PhantomObject::Skull;
  s.popupT = 0.75;
  SceneMesh a;
  a.phantom = PhantomObject::Linen;
  a.peel = 0.3;
  a.texture = "none";
  a.color = glm::dvec3(0.1, 0.2, 0.3);
  SceneMesh b;
  b.file = "meshes/bunny.off";
  b.material = "ribs";
  b.translate = glm::dvec3(0.01, -0.02, 0.1 / 3.0);
  b.scale = 2.5;
  s.meshes = {a, b};
  const Scene back = parseScene(writeScene(s), "round.toml");
  REQUIRE(back.sameContent(s));
  REQUIRE(parseScene(writeScene(defaultScene()), "d.toml").sameContent(defaultScene()));
  // Strings with quotes, backslashes and control characters, which the parser accepts from
  // escapes, are written escaped (the scene fuzzer found a site path of backslashes).
  s.site = "..\\sites\\x\"y\".toml";
  s.meshes[1].file = "a\tb\u0001\x7f\\c.off";
  REQUIRE(parseScene(writeScene(s), "round.toml").sameContent(s));
  const Scene fromEscapes =
      parseScene("site = \"a\\\\b\\\"c\"\n[[mesh]]\nphantom = \"skull\"\n", "escapes.toml");
  REQUIRE(fromEscapes.site == "a\\b\"c");
  REQUIRE(parseScene(writeScene(fromEscapes), "round.toml").sameContent(fromEscapes));
}

TEST_CASE("scene files: every bad input names the file, line and key", "[scene][scenefile]") {
  const std::string good = "[[mesh]]\nphantom = \"skull\"\n";
  struct Case {
    const char* what;
    std::string text;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"malformed", "[[mesh]\nphantom = \"skull\"\n", ""},
      {"unknown top-level key", "turntable = 3\n" + good, "turntable"},
      {"unknown mesh key", "[[mesh]]\nphantom = \"skull\"\npeeling = 0.5\n", "mesh[0].peeling"},
      {"no meshes", "turntable_deg = 3\n", "mesh"},
      {"mesh not a table array", "mesh = 3\n", "mesh"},
      {"neither phantom nor file", "[[mesh]]\npeel = 0.5\n", "mesh[0].phantom"},
      {"both phantom and file", "[[mesh]]\nphantom = \"skull\"\nfile = \"a.off\"\n",
       "mesh[0].phantom"},
      {"unknown phantom object", "[[mesh]]\nphantom = \"tail\"\n", "mesh[0].phantom"},
      {"unknown material", "[[mesh]]\nphantom = \"skull\"\nmaterial = \"gold\"\n",
       "mesh[0].material"},
      {"colour out of range", "[[mesh]]\nphantom = \"skull\"\ncolor = [1.5, 0, 0]\n",
       "mesh[0].color"},
      {"colour and material",
       "[[mesh]]\nphantom = \"skull\"\ncolor = [1, 0, 0]\nmaterial = \"bone\"\n", "mesh[0].color"},
      {"unknown texture", "[[mesh]]\nphantom = \"skull\"\ntexture = \"silk\"\n", "mesh[0].texture"},
      {"peel out of range", "[[mesh]]\nphantom = \"skull\"\npeel = 1.5\n", "mesh[0].peel"},
      {"peel wrong type", "[[mesh]]\nphantom = \"skull\"\npeel = \"half\"\n", "mesh[0].peel"},
      {"peel NaN", "[[mesh]]\nphantom = \"skull\"\npeel = nan\n", "mesh[0].peel"},
      {"scale zero", "[[mesh]]\nphantom = \"skull\"\nscale = 0\n", "mesh[0].scale"},
      {"translate arity", "[[mesh]]\nphantom = \"skull\"\ntranslate = [0, 1]\n",
       "mesh[0].translate"},
      {"lateral out of range", "lateral = -0.1\n" + good, "lateral"},
      {"turntable huge", "turntable_deg = 1e9\n" + good, "turntable_deg"},
      {"budget not an integer", "phantom_triangles = 1.5\n" + good, "phantom_triangles"},
      {"popup unknown object", "[popup]\nobject = \"tail\"\n" + good, "popup.object"},
      {"popup t out of range", "[popup]\nobject = \"liver\"\nt = 2\n" + good, "popup.t"},
      {"popup unknown key", "[popup]\nobject = \"liver\"\nspeed = 2\n" + good, "popup.speed"},
      {"site not a string", "site = 3\n" + good, "site"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    try {
      parseScene(c.text, "bad.toml");
      FAIL("accepted");
    } catch (const projection::InputError& e) {
      INFO(e.what());
      REQUIRE(e.file() == "bad.toml");
      REQUIRE(e.field() == c.field);
      REQUIRE(std::string(e.what()).find('\n') == std::string::npos);
      if (!c.field.empty() && c.field != "mesh" && c.field != "mesh[0].phantom")
        REQUIRE(e.line() > 0);
    }
  }
}

TEST_CASE("a scene's turntable, pop-up, peel and materials reach the draw items",
          "[scene][scenefile]") {
  const projection::SiteProjection sp = projection::projectSite(projection::defaultSite());
  Scene s = defaultScene();
  s.phantomTriangles = 8192;
  s.turntableDeg = 90.0;
  s.popup = PhantomObject::Heart;
  s.popupT = 1.0;
  s.meshes[static_cast<size_t>(PhantomObject::Skin)].color = glm::dvec3(0.5, 0.25, 0.125);
  const SceneInstance inst = instantiate(s, sp.viewing);
  REQUIRE(inst.items.size() == kPhantomObjects);
  // Turned a quarter: the body axis (object y) now runs along -h.
  const glm::dvec3 axis = glm::dmat3(inst.items[0].worldFromObject) * glm::dvec3(0, 1, 0);
  REQUIRE(glm::length(axis + sp.viewing.h) < 1e-12);
  // The heart is enlarged 1.5 times; its peel planes stay in the body frame.
  const glm::dmat3 heart(inst.items[static_cast<size_t>(PhantomObject::Heart)].worldFromObject);
  REQUIRE(std::abs(glm::length(heart * glm::dvec3(1, 0, 0)) - 1.5) < 1e-12);
  REQUIRE(inst.items[static_cast<size_t>(PhantomObject::Linen)].planes.size() == 1);
  REQUIRE(inst.items[static_cast<size_t>(PhantomObject::Linen)].woven);
  REQUIRE(inst.items[static_cast<size_t>(PhantomObject::Skin)].color ==
          glm::vec4(0.5f, 0.25f, 0.125f, 1.0f));
  // The woven texture on a mesh without texture coordinates is refused.
  Scene bad = meshScene(std::string(RTB_SOURCE_DIR) + "/tests/scene/data/tetrahedron.off");
  bad.meshes[0].texture = "woven";
  REQUIRE_THROWS_AS(instantiate(bad, sp.viewing), projection::InputError);
  bad.meshes[0].texture = "";
  bad.meshes[0].peel = 0.5;
  const SceneInstance fileInst = instantiate(bad, sp.viewing);
  REQUIRE(fileInst.items[0].planes.size() == 1);
}

TEST_CASE("applyPose moves a frame's phantom items as a scene with that pose places them",
          "[scene][scenefile][interaction]") {
  Scene s = defaultScene();
  s.phantomTriangles = 8192;
  s.meshes[3].translate = glm::dvec3(0.01, 0.02, -0.03);
  s.meshes[3].scale = 1.25;
  const projection::Site site = projection::defaultSite();
  scene::FrameSpec f = scene::describeFrame(s, site, 64, 48);
  // Another pose, as strokes would make it.
  Scene posed = s;
  posed.turntableDeg = -37.5;
  posed.lateral = 0.4;
  posed.popup = PhantomObject::Liver;
  posed.popupT = 0.3;
  for (size_t i = 0; i < posed.meshes.size(); ++i)
    posed.meshes[i].peel = 0.05 * double(i);
  scene::applyPose(f, s, poseOf(posed));
  const scene::FrameSpec want = scene::describeFrame(posed, site, 64, 48);
  REQUIRE(f.items.size() == want.items.size());
  for (size_t i = 0; i < f.items.size(); ++i) {
    INFO(f.items[i].name);
    REQUIRE(f.items[i].worldFromObject == want.items[i].worldFromObject);
    REQUIRE(f.items[i].planes == want.items[i].planes);
    REQUIRE(f.items[i].lightObject == want.items[i].lightObject);
  }
  REQUIRE(poseOf(s).peel[size_t(PhantomObject::Linen)] == 0.5);
  Scene reversed = s; // the same objects in another order: not the frame's scene
  std::reverse(reversed.meshes.begin(), reversed.meshes.end());
  REQUIRE_THROWS_AS(scene::applyPose(f, reversed, poseOf(s)), std::invalid_argument);
}
