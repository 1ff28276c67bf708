// scene/mesh: the strict loaders (OBJ, OFF, PLY, STL), the generated
// sphere and the placement rule.
#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <catch2/catch.hpp>
#include <sys/stat.h>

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

TEST_CASE("triangles in clusters: the same triangles, corners in order, neighbours together",
          "[scene][mesh]") {
  // An icosphere's triangles in a scrambled order: lane groups of 8 in a row that all face one
  // way, seen along z, are then rare.
  scene::Mesh sphere = scene::icosphere(5);
  const size_t n = sphere.triangles();
  std::vector<std::array<uint32_t, 3>> tris(n);
  for (size_t t = 0; t < n; ++t)
    tris[t] = {sphere.indices[3 * t], sphere.indices[3 * t + 1], sphere.indices[3 * t + 2]};
  for (size_t t = n - 1; t > 0; --t) // a fixed shuffle
    std::swap(tris[t], tris[(t * 2654435761u) % (t + 1)]);
  for (size_t t = 0; t < n; ++t)
    std::copy(tris[t].begin(), tris[t].end(), &sphere.indices[3 * t]);
  auto groupsFacingOneWay = [](const scene::Mesh& m) {
    size_t uniform = 0;
    for (size_t g = 0; g + 8 <= m.triangles(); g += 8) {
      int towards = 0;
      for (size_t t = g; t < g + 8; ++t) {
        const glm::vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                        c = m.positions[m.indices[3 * t + 2]];
        towards += glm::cross(b - a, c - a).z > 0.0f;
      }
      uniform += towards == 0 || towards == 8;
    }
    return static_cast<double>(uniform) / static_cast<double>(m.triangles() / 8);
  };
  const double before = groupsFacingOneWay(sphere);
  scene::Mesh clustered = sphere;
  scene::orderTrianglesInClusters(clustered);
  REQUIRE(clustered.positions == sphere.positions); // the vertices untouched
  REQUIRE(clustered.normals == sphere.normals);
  // The same triangles, each with its corners in the same order (the winding and the first
  // corner kept), each once.
  std::vector<std::array<uint32_t, 3>> after(n);
  for (size_t t = 0; t < n; ++t)
    after[t] = {clustered.indices[3 * t], clustered.indices[3 * t + 1],
                clustered.indices[3 * t + 2]};
  std::sort(tris.begin(), tris.end());
  std::sort(after.begin(), after.end());
  REQUIRE(after == tris);
  const double clusteredUniform = groupsFacingOneWay(clustered);
  INFO("groups of 8 facing one way: scrambled " << before << ", in clusters " << clusteredUniform);
  REQUIRE(before < 0.05);
  REQUIRE(clusteredUniform > 0.85);

  scene::Mesh none;
  scene::orderTrianglesInClusters(none); // no triangles: nothing to do
  REQUIRE(none.indices.empty());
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
  // PLY and STL.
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

namespace {

// A binary PLY of the tetrahedron, in either byte order, with the face list's length and
// index types given.
std::string binaryPly(bool bigEndian, const char* countType, const char* indexType) {
  std::string s = std::string("ply\nformat ") +
                  (bigEndian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float "
                  "z\nelement face 4\nproperty list " +
                  countType + " " + indexType + " vertex_indices\nend_header\n";
  auto put = [&](const void* p, size_t n) {
    std::string b(static_cast<const char*>(p), n);
    if (bigEndian)
      std::reverse(b.begin(), b.end());
    s += b;
  };
  auto putInt = [&](const char* type, uint32_t v) {
    const std::string t = type;
    if (t == "uchar") {
      const uint8_t x = static_cast<uint8_t>(v);
      put(&x, 1);
    } else if (t == "ushort") {
      const uint16_t x = static_cast<uint16_t>(v);
      put(&x, 2);
    } else {
      put(&v, 4);
    }
  };
  const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const auto& p : xyz)
    for (float c : p)
      put(&c, 4);
  const uint32_t faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& f : faces) {
    putInt(countType, 3);
    for (uint32_t v : f)
      putInt(indexType, v);
  }
  return s;
}

std::string binaryStl(const std::vector<std::array<float, 9>>& triangles, uint32_t declared) {
  std::string s(80, ' ');
  s.append(reinterpret_cast<const char*>(&declared), 4);
  for (const auto& t : triangles) {
    const float normal[3] = {0, 0, 0};
    s.append(reinterpret_cast<const char*>(normal), 12);
    s.append(reinterpret_cast<const char*>(t.data()), 36);
    s.append(2, '\0');
  }
  return s;
}

} // namespace

TEST_CASE("PLY and STL: every valid variant reads", "[scene][mesh]") {
  for (bool big : {false, true})
    for (const char* count : {"uchar", "ushort", "uint", "int"})
      for (const char* index : {"int", "uint", "ushort"}) {
        INFO((big ? "big" : "little") << " endian, list " << count << " " << index);
        const scene::Mesh m = scene::parsePly(binaryPly(big, count, index), "t.ply");
        REQUIRE(m.triangles() == 4);
        REQUIRE(m.positions.size() == 4);
        REQUIRE(m.positions[3] == glm::vec3(0, 0, 1));
        REQUIRE(m.indices[3 * 3 + 2] == 3u);
      }
  // ASCII with list ushort, CRLF line ends, comments, extra properties and elements.
  const std::string ascii =
      "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nelement vertex 3\r\nproperty double "
      "x\r\nproperty double y\r\nproperty double z\r\nproperty uchar red\r\nelement face "
      "1\r\nproperty list ushort uint vertex_index\r\nelement edge 1\r\nproperty int "
      "vertex1\r\nproperty int vertex2\r\nend_header\r\n0 0 0 255\r\n1 0 0 0\r\n0 1 0 "
      "9\r\n4 0 1 2 1\r\n0 1\r\n";
  REQUIRE(scene::parsePly(ascii, "a.ply").triangles() == 2);
  // A binary STL: corners at the same position become one vertex.
  const scene::Mesh stl = scene::parseStl(
      binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {1, 0, 0, 1, 1, 0, 0, 1, 0}}, 2), "t.stl");
  REQUIRE(stl.triangles() == 2);
  REQUIRE(stl.positions.size() == 4);
  // A binary STL whose 80-byte header begins with "solid" is still binary.
  std::string solidHeader = binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}}, 1);
  solidHeader.replace(0, 5, "solid");
  REQUIRE(scene::parseStl(solidHeader, "s.stl").triangles() == 1);
}

TEST_CASE("hostile PLY and STL files are one input error each", "[scene][mesh]") {
  struct Case {
    const char* what;
    std::string bytes;
    const char* says;
    int line; // -1: not checked
  };
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty "
                           "float y\nproperty float z\nelement face 1\nproperty list uchar int "
                           "vertex_indices\nend_header\n";
  std::string nanStl = binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}}, 1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nanStl[84 + 12 + 16], &nan, 4); // the second corner's y
  const std::vector<Case> cases = {
      // Each of these crashed, aborted or hung the reader used before.
      {"a property before any element (43 bytes)",
       "ply\nformat ascii 1.0\nproperty float x\nend_header\n", "a property before any element", 3},
      {"2^31 vertices",
       "ply\nformat binary_little_endian 1.0\nelement vertex 2147483648\n"
       "property float x\nend_header\n",
       "larger than the", 3},
      {"4e9 vertices", "ply\nformat ascii 1.0\nelement vertex 4000000000\nend_header\n",
       "larger than the", 3},
      {"more vertices than the file holds",
       "ply\nformat binary_little_endian 1.0\nelement vertex 100000000\nproperty float x\n"
       "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
       "vertex_indices\nend_header\n",
       "need at least 1200000001 bytes", 0},
      {"no end_header", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n",
       "no end_header", 0},
      {"only the first two lines", "ply\nformat ascii 1.0\n", "no end_header", 0},
      {"unknown entry", "ply\nformat ascii 1.0\nelemnt vertex 3\nend_header\n",
       "unknown PLY header line \"elemnt\"", 3},
      {"not PLY", "plx\n", "not a PLY file", 0},
      {"unknown format", "ply\nformat binary 1.0\nend_header\n", "unknown PLY format", 2},
      {"no faces",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float "
       "y\nproperty float z\nend_header\n0 0 0\n",
       "no faces", 0},
      {"no z",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float "
       "y\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0\n3 0 0 0\n",
       "no property z", 3},
      {"a float list length",
       "ply\nformat ascii 1.0\nelement face 1\nproperty list float int "
       "vertex_indices\nend_header\n",
       "length type must be an integer", 4},
      {"index out of range", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "out of range", 13},
      {"negative index", head + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "out of range", 13},
      {"a face of two", head + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "at least 3", 13},
      {"NaN coordinate", head + "0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "not finite", 11},
      {"not a number", head + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "\"zero\" is not a number", 11},
      {"trailing data", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n7\n", "unexpected data", 14},
      {"truncated body", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "truncated", 0},
      {"a list longer than the file",
       "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float "
       "y\nproperty float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n" +
           std::string(36, '\0') + std::string("\xff\xff\xff\xff", 4) + std::string(12, '\0'),
       "truncated", 0},
      {"escape in a header word", "ply\nformat ascii 1.0\n\x1b[2J 1\nend_header\n", "\"\\x1b[2J\"",
       3},
      // STL
      {"STL: non-numeric coordinate",
       "solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 zero 0\nvertex 0 1 "
       "0\nendloop\nendfacet\nendsolid t\n",
       "\"zero\" is not a number", 5},
      {"STL: truncated ASCII", "solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\n",
       "truncated", 0},
      {"STL: misspelt keyword", "solid t\nfacet normal 0 0 0\nouter lop\n", "expected \"loop\"", 3},
      {"STL: no facets", "solid t\nendsolid t\n", "no faces", 0},
      {"STL: data after endsolid", "solid t\nendsolid t\nfacet\n", "unexpected data", 3},
      {"STL: binary, size does not match", binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}}, 5),
       "truncated or malformed binary STL", 0},
      {"STL: NaN in binary", nanStl, "triangle 0, corner 2: coordinate y is not finite", 0},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    const bool stl = std::string(c.what).rfind("STL", 0) == 0;
    try {
      const scene::Mesh m = stl ? scene::parseStl(c.bytes, "bad") : scene::parsePly(c.bytes, "bad");
      FAIL("accepted, " << m.triangles() << " triangles");
    } catch (const projection::InputError& e) {
      INFO(e.what());
      REQUIRE(e.file() == "bad");
      REQUIRE(std::string(e.what()).find(c.says) != std::string::npos);
      if (c.line >= 0)
        REQUIRE(e.line() == c.line);
      REQUIRE(std::string(e.what()).find('\n') == std::string::npos);
    }
  }
}

TEST_CASE("mesh files: directories, FIFOs and devices are refused unread", "[scene][mesh]") {
  Scratch s;
  fs::create_directory(s.dir / "dir.ply");
  REQUIRE(::mkfifo((s.dir / "fifo.stl").c_str(), 0600) == 0);
  fs::create_symlink("/dev/zero", s.dir / "zero.ply");
  fs::create_symlink("/dev/urandom", s.dir / "random.off");
  for (const char* name : {"dir.ply", "fifo.stl", "zero.ply", "random.off"}) {
    INFO(name);
    REQUIRE_THROWS_WITH(scene::loadMesh((s.dir / name).string()),
                        Catch::Contains("directory") || Catch::Contains("not a regular file"));
  }
}
