#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include <projection/errors.h>
#include <projection/toml_fields.h>
#include <scene/mesh.h>

namespace scene {
namespace {

using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw projection::InputError(path, 0, "", why);
}

// OpenMesh reports problems on its own streams; the testbed reports them as one line.
struct QuietOpenMesh {
  QuietOpenMesh() {
    omerr().disable();
    omlog().disable();
    omout().disable();
  }
};

// The vertex and face counts a PLY header declares.
std::pair<size_t, size_t> plyCounts(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  size_t vertices = 0, faces = 0;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string w, kind;
    size_t n = 0;
    words >> w;
    if (w == "element" && (words >> kind >> n)) {
      if (kind == "vertex")
        vertices = n;
      else if (kind == "face")
        faces = n;
    }
    if (w == "end_header")
      break;
  }
  return {vertices, faces};
}

// What OpenMesh does not check: a binary STL's size must match its triangle count, an
// ASCII STL must end with "endsolid".
void checkPlyOrStl(const std::string& path, const std::string& ext) {
  if (ext != ".stl")
    return;
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50 * static_cast<uint64_t>(n))
      return; // a complete binary STL
  }
  if (bytes.rfind("solid", 0) == 0) {
    if (bytes.find("endsolid") == std::string::npos)
      fail(path, "truncated ASCII STL (no endsolid)");
    return;
  }
  fail(path, "truncated or malformed binary STL (its size does not match its triangle count)");
}

} // namespace

Mesh loadMesh(const std::string& path) {
  static QuietOpenMesh quiet;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    fail(path, "cannot open mesh file (no such file)");
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext != ".obj" && ext != ".off" && ext != ".ply" && ext != ".stl")
    fail(path, "unknown mesh format \"" + ext + "\" (expected .obj, .off, .ply or .stl)");
  Mesh m;
  if (ext == ".off" || ext == ".obj") {
    const std::string text = projection::readTextFile(path, "mesh file");
    m = ext == ".off" ? parseOff(text, path) : parseObj(text, path);
  } else {
    checkPlyOrStl(path, ext);
    OMesh om;
    OpenMesh::IO::Options opt;
    if (!OpenMesh::IO::read_mesh(om, path, opt))
      fail(path, "cannot read mesh (malformed or truncated " + ext.substr(1) + " file)");
    if (om.n_faces() == 0)
      fail(path,
           "mesh has no faces (or none that could be read: truncated, or indices out of range)");
    if (ext == ".ply") {
      const auto [vertices, faces] = plyCounts(path);
      // A polygon becomes one or more triangles: fewer triangles than faces declared means
      // faces were dropped (truncated file, indices out of range).
      if (om.n_vertices() != vertices || om.n_faces() < faces)
        fail(path, fmt::format("{} vertices and {} faces declared, {} and {} read (truncated, or "
                               "indices out of range)",
                               vertices, faces, om.n_vertices(), om.n_faces()));
    }
    m.positions.reserve(om.n_vertices());
    for (const auto& v : om.vertices()) {
      const auto p = om.point(v);
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(p[k]) || std::abs(p[k]) > kMaxCoordinate)
          fail(path, "vertex " + std::to_string(v.idx()) + " has a non-finite or huge coordinate");
      m.positions.emplace_back(p[0], p[1], p[2]);
    }
    for (const auto& f : om.faces())
      for (const auto& v : om.fv_range(f))
        m.indices.push_back(static_cast<uint32_t>(v.idx()));
  }
  computeNormals(m);
  return m;
}

void computeNormals(Mesh& m) {
  m.normals.assign(m.positions.size(), glm::vec3(0.0f));
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                    c = m.positions[m.indices[t + 2]];
    const glm::vec3 n = glm::cross(b - a, c - a); // length: twice the area
    for (int k = 0; k < 3; ++k)
      m.normals[m.indices[t + k]] += n;
  }
  for (glm::vec3& n : m.normals) {
    const float l = glm::length(n);
    n = l > 0.0f ? n / l : glm::vec3(0.0f, 0.0f, 1.0f);
  }
}

Mesh icosphere(int subdivisions) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  Mesh m;
  m.positions = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  m.indices = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
               4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
               6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
  for (glm::vec3& p : m.positions)
    p = glm::normalize(p);
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end())
        return it->second;
      const uint32_t i = static_cast<uint32_t>(m.positions.size());
      m.positions.push_back(glm::normalize(m.positions[a] + m.positions[b]));
      mid.emplace(key, i);
      return i;
    };
    std::vector<uint32_t> next;
    next.reserve(m.indices.size() * 4);
    for (size_t k = 0; k < m.indices.size(); k += 3) {
      const uint32_t a = m.indices[k], b = m.indices[k + 1], c = m.indices[k + 2];
      const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    m.indices.swap(next);
  }
  m.normals = m.positions;
  return m;
}

Bounds boundsOf(const Mesh& mesh) {
  Bounds b{glm::dvec3(std::numeric_limits<double>::infinity()),
           glm::dvec3(-std::numeric_limits<double>::infinity())};
  for (const glm::vec3& p : mesh.positions) {
    b.lo = glm::min(b.lo, glm::dvec3(p));
    b.hi = glm::max(b.hi, glm::dvec3(p));
  }
  return b;
}

glm::dmat4 lieUnderWindow(const projection::Viewing& w, double scale, const Bounds& box) {
  const glm::dvec3 anchor(0.5 * (box.lo.x + box.hi.x), 0.5 * (box.lo.y + box.hi.y), box.hi.z);
  const glm::dvec3 target = w.C - 0.005 * w.height * w.n;
  // worldFromObject = [scale h, scale u, scale n, target - scale (R anchor)].
  glm::dmat4 m(1.0);
  m[0] = glm::dvec4(scale * w.h, 0.0);
  m[1] = glm::dvec4(scale * w.u, 0.0);
  m[2] = glm::dvec4(scale * w.n, 0.0);
  m[3] = glm::dvec4(target - scale * (anchor.x * w.h + anchor.y * w.u + anchor.z * w.n), 1.0);
  return m;
}

glm::dmat4 placeOnWindow(const Mesh& mesh, const projection::Viewing& w) {
  const Bounds box = boundsOf(mesh);
  const glm::dvec3 extent = box.hi - box.lo;
  const double sx = extent.x > 0 ? w.width / extent.x : std::numeric_limits<double>::infinity();
  const double sy = extent.y > 0 ? w.height / extent.y : std::numeric_limits<double>::infinity();
  double scale = 0.9 * std::min(sx, sy);
  if (!std::isfinite(scale))
    scale = 1.0;
  return lieUnderWindow(w, scale, box);
}

} // namespace scene
