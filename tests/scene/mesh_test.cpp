// scene/mesh: the basic loader (OBJ, OFF, PLY, STL through OpenMesh), the generated
// sphere and the placement rule.
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include <projection/errors.h>
#include <projection/site.h>
#include <scene/mesh.h>

#include "test_util.h"

namespace fs = std::filesystem;

namespace {

using testutil::Scratch;

// A tetrahedron, outward counter-clockwise faces, in each text format.
const char* kObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
const char* kOff = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
const char* kPly = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
                   "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

std::string stlFacet(const char* a, const char* b, const char* c) {
  return std::string("facet normal 0 0 0\nouter loop\nvertex ") + a + "\nvertex " + b +
         "\nvertex " + c + "\nendloop\nendfacet\n";
}

} // namespace

TEST_CASE("meshes load from OBJ, OFF, PLY and STL", "[scene][mesh]") {
  Scratch s;
  const std::string stl =
      "solid t\n" + stlFacet("0 0 0", "0 1 0", "1 0 0") + stlFacet("0 0 0", "1 0 0", "0 0 1") +
      stlFacet("0 0 0", "0 0 1", "0 1 0") + stlFacet("1 0 0", "0 1 0", "0 0 1") + "endsolid t\n";
  for (const std::string& path : {s.write("t.obj", kObj), s.write("t.off", kOff),
                                  s.write("t.ply", kPly), s.write("t.stl", stl)}) {
    INFO(path);
    const scene::Mesh m = scene::loadMesh(path);
    REQUIRE(m.triangles() == 4);
    REQUIRE(m.normals.size() == m.positions.size());
    // Outward normals: every vertex normal points away from the centroid.
    const glm::vec3 centre(0.25f);
    for (size_t i = 0; i < m.positions.size(); ++i)
      REQUIRE(glm::dot(m.normals[i], m.positions[i] - centre) > 0.0f);
  }
  // A quad face is triangulated as a fan.
  const scene::Mesh quad =
      scene::loadMesh(s.write("q.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"));
  REQUIRE(quad.triangles() == 2);
}

TEST_CASE("bad mesh files are one input error naming the file", "[scene][mesh]") {
  Scratch s;
  const std::vector<std::string> bad = {
      (s.dir / "missing.obj").string(),
      s.write("t.xyz", kObj),
      s.write("nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"),
      s.write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"),
      s.write("huge.obj", "v 0 0 0\nv 1e30 0 0\nv 0 1 0\nf 1 2 3\n"),
      s.write("empty.off", ""),
  };
  for (const std::string& path : bad) {
    INFO(path);
    try {
      scene::loadMesh(path);
      FAIL("accepted");
    } catch (const projection::InputError& e) {
      REQUIRE(e.file() == path);
      REQUIRE(std::string(e.what()).find('\n') == std::string::npos);
    }
  }
}

TEST_CASE("the icosphere and the placement rule", "[scene][mesh]") {
  const scene::Mesh sphere = scene::icosphere(3);
  REQUIRE(sphere.triangles() == 20u * 64u);
  for (const glm::vec3& p : sphere.positions)
    REQUIRE(std::abs(glm::length(p) - 1.0f) < 1e-6f);
  const projection::SiteProjection sp = projection::projectSite(projection::defaultSite());
  const glm::dmat4 m = scene::placeOnWindow(sphere, sp.viewing);
  double top = -1e9;
  glm::dvec2 lo(1e9), hi(-1e9);
  for (const glm::vec3& p : sphere.positions) {
    const glm::dvec3 w = glm::dvec3(m * glm::dvec4(glm::dvec3(p), 1.0)) - sp.viewing.C;
    top = std::max(top, glm::dot(w, sp.viewing.n));
    const glm::dvec2 q(glm::dot(w, sp.viewing.h), glm::dot(w, sp.viewing.u));
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
  }
  // Just under the window plane, centred, filling 90 % of the narrower extent.
  REQUIRE(top < 0.0);
  REQUIRE(top > -0.01 * sp.viewing.height);
  REQUIRE(std::abs(lo.x + hi.x) < 1e-3);
  REQUIRE(std::abs(lo.y + hi.y) < 1e-3);
  REQUIRE(std::abs((hi.x - lo.x) - 0.9 * sp.viewing.width) < 1e-3);
}

TEST_CASE("robust loading: every bad mesh names the file and the line", "[scene][mesh]") {
  struct Case {
    const char* what;
    const char* ext;
    std::string text;
    int line; // 0: no line (the problem is at the end of the file or the whole file)
  };
  const std::vector<Case> cases = {
      {"truncated vertices", "off", "OFF\n4 1 0\n0 0 0\n1 0 0\n", 0},
      {"truncated faces", "off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 0},
      {"index out of range", "off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", 6},
      {"negative index", "off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", 6},
      {"face of two vertices", "off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", 6},
      {"face shorter than its size", "off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", 6},
      {"NaN coordinate", "off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", 4},
      {"huge coordinate", "off", "OFF\n3 1 0\n0 0 0\n1e30 0 0\n0 1 0\n3 0 1 2\n", 4},
      {"no faces", "off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", 0},
      {"not a number", "off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", 4},
      {"trailing data", "off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n", 7},
      {"OFF variant", "off", "COFF\n3 1 0\n0 0 0 1 1 1 1\n", 1},
      {"empty", "off", "", 0},
      {"obj index out of range", "obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", 4},
      {"obj negative index", "obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n", 4},
      {"obj index 0", "obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", 4},
      {"obj face of two", "obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", 3},
      {"obj NaN", "obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n", 2},
      {"obj unknown statement", "obj", "v 0 0 0\nvx 1 0 0\n", 2},
      {"obj no faces", "obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", 0},
  };
  Scratch s;
  for (const Case& c : cases) {
    INFO(c.what);
    const std::string path = s.write(std::string("bad.") + c.ext, c.text);
    try {
      scene::loadMesh(path);
      FAIL("accepted");
    } catch (const projection::InputError& e) {
      INFO(e.what());
      REQUIRE(e.file() == path);
      REQUIRE(e.line() == c.line);
      REQUIRE(std::string(e.what()).find('\n') == std::string::npos);
    }
  }
  // PLY and STL (read through OpenMesh, checked around it).
  const std::string plyHead =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n";
  std::string stl(80, '\0');
  const uint32_t five = 5; // declares 5 triangles, holds 1
  stl.append(reinterpret_cast<const char*>(&five), 4).append(50, '\0');
  for (const std::pair<std::string, std::string>& bad :
       {std::pair<std::string, std::string>{"truncated.ply", plyHead + "3 0 1 2\n"},
        {"range.ply", plyHead + "3 0 1 2\n3 0 1 7\n"},
        {"truncated.stl", stl},
        {"truncated_ascii.stl", "solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\n"}}) {
    INFO(bad.first);
    const std::string path = s.write(bad.first, bad.second);
    REQUIRE_THROWS_AS(scene::loadMesh(path), projection::InputError);
  }
  // Polygons are triangulated as fans, in both text formats.
  REQUIRE(scene::parseOff("OFF\n5 1 0\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n5 0 1 2 3 4\n", "p.off")
              .triangles() == 3);
  REQUIRE(scene::parseObj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1 2/2/2 3//3 4\n", "p.obj")
              .triangles() == 2);
}

TEST_CASE("the real meshes from libcgal-demo load and render", "[scene][mesh]") {
  // scripts/fetch-meshes.sh (run by test.sh) puts them in the cache; they must be there.
  const fs::path cache = fs::path(RTB_SOURCE_DIR) / ".cache" / "meshes";
  const std::pair<const char*, size_t> meshes[] = {{"bunny00.off", 75408}, {"head.off", 2918},
                                                   {"femur.off", 7798},    {"elephant.off", 5558},
                                                   {"cow.off", 5804},      {"fandisk.off", 12946}};
  for (const auto& [name, triangles] : meshes) {
    INFO(name << " (run scripts/fetch-meshes.sh)");
    REQUIRE(fs::exists(cache / name));
    const scene::Mesh m = scene::loadMesh((cache / name).string());
    REQUIRE(m.triangles() == triangles);
  }
}
