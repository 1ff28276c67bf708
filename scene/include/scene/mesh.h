// Triangle meshes: loading (OBJ, OFF, PLY, STL by strict readers of our own), a generated sphere,
// and the rule that places a mesh on the projection window.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include <projection/viewing.h>

namespace scene {

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals; // one per position, unit length
  std::vector<uint32_t> indices;  // three per triangle, counter-clockwise seen from outside
  size_t triangles() const { return indices.size() / 3; }
};

// Largest absolute coordinate accepted in a mesh file.
inline constexpr float kMaxCoordinate = 1e6f;

// Reads a mesh (OBJ, OFF, PLY or STL, by the file's extension) with the testbed's strict
// readers below: the file is read once into memory within projection::kMaxMeshFileBytes
// (a regular file only) and parsed there. Faces with more than three vertices are
// triangulated as fans. Vertex normals are computed (area-weighted face normals);
// normals in the file are not used. Throws projection::InputError naming the file (and,
// where it can, the line) for a file that cannot be read, an unknown format, a truncated
// file, an index out of range or negative, a face of fewer than 3 vertices, non-finite or
// huge coordinates, or no faces; no partial mesh.
Mesh loadMesh(const std::string& path);

// The strict readers, on bytes in memory (`name` is used in errors). Plain OFF only
// (not COFF, NOFF, ...); OBJ: v and f (v, v/t, v/t/n, v//n; negative, relative indices
// are refused), other statements that carry no geometry are ignored. PLY: ascii and both
// binary formats, the header checked against the file's size before the body is read
// (mesh_ply.cpp); the vertex element's x, y, z and the face element's vertex_indices
// list (any integer types) are used. STL: binary or ASCII, corners at the same position
// joined into one vertex. No normals.
Mesh parseOff(std::string_view text, const std::string& name);
Mesh parseObj(std::string_view text, const std::string& name);
Mesh parsePly(std::string_view bytes, const std::string& name);
Mesh parseStl(std::string_view bytes, const std::string& name);

// Area-weighted vertex normals from the triangles (unit length; +z where undefined).
void computeNormals(Mesh& mesh);

// Renumbers the vertices in the order the triangles first use them (positions and normals
// moved alike; a vertex no triangle uses is dropped); the triangles and their order stay. A
// renderer that reads each triangle's vertices then walks the vertex arrays forwards, not
// all over them: the phantom's meshes, as decimation leaves them, draw a million triangles 7 %
// faster so (docs/benchmarks.md).
void orderVerticesByFirstUse(Mesh& mesh);

// The most triangles and vertices of a cluster in orderTrianglesInClusters, and the weight it
// gives to like facing against compactness (meshoptimizer's cone weight, in [0, 1]).
inline constexpr size_t kClusterTriangles = 128;
inline constexpr size_t kClusterVertices = 255;
inline constexpr float kClusterConeWeight = 0.5f;

// Reorders the triangles into clusters, one after another, each of at most kClusterTriangles
// triangles over at most kClusterVertices vertices, grown from neighbours that face alike
// (meshoptimizer's meshlet builder). Each triangle keeps its corners in their order; the
// vertices are not touched (orderVerticesByFirstUse after it, for their order). A cluster is
// drawn by a run of lanes of triangles that face alike and lie close together: with back faces
// culled, whole lane groups are dropped after the facing test, and the tiles' records come from
// fewer, nearer places (docs/benchmarks.md, the eleventh sitting).
void orderTrianglesInClusters(Mesh& mesh);

// The unit sphere as a subdivided icosahedron: 20 * 4^subdivisions triangles.
Mesh icosphere(int subdivisions);

// The placement rule for a mesh on a site's window: its object axes x, y, z go along the
// window's h, u and n; it is scaled uniformly so its footprint (x, y extent) fills 90 % of
// the window; its footprint is centred on the window centre; and it lies just under the
// window plane, its highest point 0.5 % of the window height below it, so that the
// paper's near plane (near = d, the window itself) keeps all of it: it is seen through
// the table top. Returns worldFromObject.
glm::dmat4 placeOnWindow(const Mesh& mesh, const projection::Viewing& window);

// The axis-aligned bounding box of a mesh's positions.
struct Bounds {
  glm::dvec3 lo, hi;
};
Bounds boundsOf(const Mesh& mesh);

// The common part of the placement rules: object x, y, z along h, u, n, scaled by
// `scale`, the top centre of `box` 0.5 % of the window height under the window centre.
glm::dmat4 lieUnderWindow(const projection::Viewing& window, double scale, const Bounds& box);

} // namespace scene
