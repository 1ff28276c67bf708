#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

#include <scene/lod.h>

namespace scene {
namespace {

// The representative of a vertex after the collapses replayed so far.
uint32_t find(std::vector<uint32_t>& parent, uint32_t v) {
  uint32_t root = v;
  while (parent[root] != root)
    root = parent[root];
  while (parent[v] != root) {
    const uint32_t next = parent[v];
    parent[v] = root;
    v = next;
  }
  return root;
}

} // namespace

LodMesh meshAtLevel(const Mesh& full, const ProgressiveChain& chain, uint64_t triangles) {
  if (full.positions.size() != chain.vertices || full.triangles() != chain.triangles)
    throw std::invalid_argument("scene::meshAtLevel: the chain is of another mesh");
  size_t k = 0;
  if (triangles < chain.triangles)
    k = std::min(chain.collapses.size(),
                 static_cast<size_t>((chain.triangles - triangles + 1) / 2));
  std::vector<uint32_t> parent(chain.vertices);
  std::iota(parent.begin(), parent.end(), 0u);
  for (size_t i = 0; i < k; ++i)
    parent[chain.collapses[i].from] = chain.collapses[i].to;
  LodMesh out;
  out.collapses = k;
  std::vector<uint32_t> index(chain.vertices, UINT32_MAX);
  std::vector<uint32_t> corner;
  corner.reserve(full.indices.size());
  for (size_t t = 0; t < full.triangles(); ++t) {
    const uint32_t a = find(parent, full.indices[3 * t]), b = find(parent, full.indices[3 * t + 1]),
                   c = find(parent, full.indices[3 * t + 2]);
    if (a == b || b == c || a == c)
      continue;
    out.faceOf.push_back(static_cast<uint32_t>(t));
    corner.insert(corner.end(), {a, b, c});
    index[a] = index[b] = index[c] = 0; // live
  }
  for (uint32_t v = 0; v < chain.vertices; ++v)
    if (index[v] == 0) {
      index[v] = static_cast<uint32_t>(out.vertexOf.size());
      out.vertexOf.push_back(v);
      out.mesh.positions.push_back(full.positions[v]);
    }
  out.mesh.indices.reserve(corner.size());
  for (uint32_t v : corner)
    out.mesh.indices.push_back(index[v]);
  computeNormals(out.mesh);
  return out;
}

TexturedMesh carriedTexture(const TexturedMesh& full, const LodMesh& level) {
  TexturedMesh out;
  out.view.reserve(level.faceOf.size());
  // (level vertex, the full textured mesh's corner vertex) -> a vertex of its own
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> copies;
  for (size_t t = 0; t < level.faceOf.size(); ++t) {
    const uint32_t f = level.faceOf[t];
    out.view.push_back(full.view[f]);
    for (int k = 0; k < 3; ++k) {
      const uint32_t at = level.mesh.indices[3 * t + k];
      const uint32_t was = full.mesh.indices[3 * size_t(f) + k];
      auto [it, added] = copies.try_emplace({at, was}, uint32_t(out.mesh.positions.size()));
      if (added) {
        out.mesh.positions.push_back(level.mesh.positions[at]);
        out.mesh.normals.push_back(level.mesh.normals[at]);
        out.uvs.push_back(full.uvs[was]);
        out.source.push_back(level.vertexOf[at]);
      }
      out.mesh.indices.push_back(it->second);
    }
  }
  return out;
}

TexturedMesh reprojectedTexture(const LodMesh& level,
                                const std::array<PhotoCamera, kPhotoViews>& cameras) {
  TexturedMesh out = projectTexture(level.mesh, cameras);
  for (uint32_t& s : out.source)
    s = level.vertexOf[s];
  return out;
}

std::vector<uint64_t> lodLadder(uint64_t full) {
  std::vector<uint64_t> ladder{full};
  const uint64_t smallest =
      std::max<uint64_t>(4, static_cast<uint64_t>(std::ceil(kSmallestLevel * double(full))));
  for (double f = 0.8; double(full) * f > double(smallest); f *= 0.8)
    ladder.push_back(static_cast<uint64_t>(std::llround(double(full) * f)));
  if (ladder.back() > smallest)
    ladder.push_back(smallest);
  return ladder;
}

LodChoice chooseLod(std::vector<LodTiming> levels, double targetFps) {
  if (levels.empty() || !(targetFps > 0.0))
    throw std::invalid_argument("scene::chooseLod: no levels, or a target of 0 or below");
  std::sort(levels.begin(), levels.end(),
            [](const LodTiming& a, const LodTiming& b) { return a.triangles > b.triangles; });
  LodChoice c;
  c.targetFps = targetFps;
  c.budgetMs = 1000.0 * kLodMargin / targetFps;
  c.levels = std::move(levels);
  c.chosen = c.levels.size() - 1;
  for (size_t i = 0; i < c.levels.size(); ++i)
    if (c.levels[i].ms <= c.budgetMs) {
      c.chosen = i, c.met = true;
      break;
    }
  return c;
}

} // namespace scene
