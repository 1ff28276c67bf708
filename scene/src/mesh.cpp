#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>

#include <fmt/format.h>
#include <meshoptimizer.h>

#include <projection/errors.h>
#include <projection/input.h>
#include <scene/mesh.h>

namespace scene {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw projection::InputError(path, 0, "", why);
}

} // namespace

Mesh loadMesh(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext != ".obj" && ext != ".off" && ext != ".ply" && ext != ".stl")
    fail(path,
         "unknown mesh format " + projection::quote(ext) + " (expected .obj, .off, .ply or .stl)");
  // Read once, within bounds; the parsers see only these bytes.
  const std::string bytes =
      projection::readInputFile(path, "mesh file", projection::kMaxMeshFileBytes);
  Mesh m = ext == ".off"   ? parseOff(bytes, path)
           : ext == ".obj" ? parseObj(bytes, path)
           : ext == ".ply" ? parsePly(bytes, path)
                           : parseStl(bytes, path);
  computeNormals(m); // every reader refuses a mesh without faces
  return m;
}

void orderVerticesByFirstUse(Mesh& mesh) {
  constexpr uint32_t kUnused = ~0u;
  std::vector<uint32_t> renumber(mesh.positions.size(), kUnused);
  uint32_t next = 0;
  for (uint32_t& i : mesh.indices) {
    if (renumber[i] == kUnused)
      renumber[i] = next++;
    i = renumber[i];
  }
  std::vector<glm::vec3> positions(next), normals(mesh.normals.empty() ? 0 : next);
  for (size_t v = 0; v < renumber.size(); ++v) {
    if (renumber[v] == kUnused)
      continue;
    positions[renumber[v]] = mesh.positions[v];
    if (!normals.empty())
      normals[renumber[v]] = mesh.normals[v];
  }
  mesh.positions = std::move(positions);
  mesh.normals = std::move(normals);
}

void orderTrianglesInClusters(Mesh& mesh) {
  if (mesh.indices.empty())
    return;
  const size_t bound =
      meshopt_buildMeshletsBound(mesh.indices.size(), kClusterVertices, kClusterTriangles);
  std::vector<meshopt_Meshlet> clusters(bound);
  std::vector<unsigned int> vertices(bound * kClusterVertices);
  std::vector<unsigned char> corners(bound * kClusterTriangles * 3);
  clusters.resize(meshopt_buildMeshlets(
      clusters.data(), vertices.data(), corners.data(), mesh.indices.data(), mesh.indices.size(),
      &mesh.positions[0].x, mesh.positions.size(), sizeof(glm::vec3), kClusterVertices,
      kClusterTriangles, kClusterConeWeight));
  std::vector<uint32_t> indices;
  indices.reserve(mesh.indices.size());
  for (const meshopt_Meshlet& c : clusters)
    for (size_t k = 0; k < size_t(c.triangle_count) * 3; ++k)
      indices.push_back(vertices[c.vertex_offset + corners[c.triangle_offset + k]]);
  if (indices.size() != mesh.indices.size()) // every triangle in exactly one cluster
    throw std::logic_error("orderTrianglesInClusters: the clusters lost triangles");
  mesh.indices = std::move(indices);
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
