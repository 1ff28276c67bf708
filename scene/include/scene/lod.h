// Adaptive detail (paper section 3.2): a progressive chain of edge collapses recorded
// once by OpenMesh's Decimater on the outer layer (or any closed mesh), a mesh at any
// level of it in milliseconds, and the two ways of texturing a level from the
// photographs: the coordinates the decimater carried along, and the coordinates
// re-projected from the three focal points (docs/adaptive.md).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include <scene/mesh.h>
#include <scene/photographs.h>

namespace scene {

// One halfedge collapse: vertex `from` is merged into vertex `to`, which keeps its
// position; on a closed mesh the two triangles of the edge go.
struct Collapse {
  uint32_t from = 0, to = 0;
  bool operator==(const Collapse&) const = default;
};

// The collapses in the order the decimater took them: every prefix is a closed,
// manifold, consistently oriented mesh (a level).
struct ProgressiveChain {
  uint32_t vertices = 0, triangles = 0; // of the full mesh
  std::vector<Collapse> collapses;
  // The triangles after the first k collapses.
  uint64_t trianglesAfter(size_t k) const { return triangles - 2 * uint64_t(k); }
  uint64_t smallest() const { return trianglesAfter(collapses.size()); }
};

// The smallest level the outer layer's chain reaches: 2 % of the full mesh (the
// lowest level of the study), with 4 triangles as the floor.
inline constexpr double kSmallestLevel = 0.02;

// OpenMesh's Decimater on a closed mesh, every collapse recorded, down to
// `smallestTriangles` (or as far as it can go): quadric error as the priority (flat
// regions, where the surface's curvature is low, go first), normal flipping (no face
// turns by 90 degrees or more), normal deviation (60 degrees at most from the original
// normals: the curvature limit) and aspect ratio (8 at most), the last two loosened in
// steps (120 and 30, then 180 and any) only once the strictest can go no further. The
// same criteria as scene::decimate. Throws std::runtime_error for a mesh OpenMesh
// refuses.
ProgressiveChain recordChain(const Mesh& mesh, uint64_t smallestTriangles);

// A level of a chain: its live vertices compacted, normals recomputed.
struct LodMesh {
  Mesh mesh;
  std::vector<uint32_t> faceOf;   // per triangle: the full mesh's triangle it continues
  std::vector<uint32_t> vertexOf; // per vertex: the full mesh's vertex
  size_t collapses = 0;           // how many of the chain's collapses made it
};

// The level with at most `triangles` triangles (the first prefix of the chain that has
// no more; the chain's smallest where it does not reach so low), by replaying the
// collapses as a union-find over the vertices: what OpenMesh's collapses make, face for
// face, in time linear in the mesh.
LodMesh meshAtLevel(const Mesh& full, const ProgressiveChain& chain, uint64_t triangles);

// (b) What one gets without re-projection: the full textured mesh's per-corner texture
// coordinates carried along as a decimater carries a corner's attributes (a corner keeps
// its coordinate when the collapse moves it onto another vertex), each triangle keeping
// its view. `full` is projectTexture of the chain's full mesh.
TexturedMesh carriedTexture(const TexturedMesh& full, const LodMesh& level);

// (c) The level re-projected from the focal points: projectTexture of its mesh (every
// triangle the view it faces most, boundary vertices split, coordinates projected from
// the new positions), `source` in the full mesh's vertices.
TexturedMesh reprojectedTexture(const LodMesh& level,
                                const std::array<PhotoCamera, kPhotoViews>& cameras);

// Adaptive start-up: the levels tried, largest first, with their frame times.
struct LodTiming {
  uint64_t triangles = 0; // of the outer layer
  double ms = 0.0;        // median frame time of the whole scene with it
};
struct LodChoice {
  double targetFps = 0.0;
  double budgetMs = 0.0; // the frame time a level must meet: kLodMargin / targetFps
  std::vector<LodTiming> levels;
  size_t chosen = 0; // index into levels
  bool met = false;  // false: no level meets the budget; the smallest is chosen
};
// A level meets a target when its frame time is within this fraction of the target's
// period (the rest is left for the host's other work: the window, input, the display).
inline constexpr double kLodMargin = 0.8;

// The outer-layer counts tried at start-up: the full mesh, then levels a factor 0.8
// apart down to kSmallestLevel of it (100, 80, 64, 51, ... 2.3, 2 %).
std::vector<uint64_t> lodLadder(uint64_t fullTriangles);

// The largest level (by triangles) whose time meets 1000 kLodMargin / targetFps; the
// smallest when none does. Monotone: a higher target never chooses more triangles.
LodChoice chooseLod(std::vector<LodTiming> levels, double targetFps);

} // namespace scene
