// From a labelled volume to the phantom's meshes: one closed, outward-oriented
// iso-surface per Table 1 object (OpenVDB's volume-to-mesh), then each to its triangle
// budget by OpenMesh's Decimater (docs/scene.md, "From the scan to the meshes").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <scene/mesh.h>
#include <scene/phantom.h>
#include <scene/volume.h>

namespace scene {

// The voxels an object's surface encloses: its own label, except the skin (every label
// of the body: skin, tissue and the objects inside it) and the linen (everything but
// air), so that the surfaces nest as the layers of a body do.
bool inRegion(PhantomObject object, uint8_t label);

// Checks a labelled volume before surfaces are made from it: every Table 1 object has a
// label with voxels, and no object's region reaches the border of the grid (its surface
// would be open there). Throws projection::InputError naming `file` and what is wrong.
void checkVolume(const Volume& volume, const std::string& file);

// The iso-surface of an object's region: its mask smoothed by a Gaussian of sigma 0.7
// voxels, sampled `supersample` times finer by trilinear interpolation, contoured at
// 0.5 by OpenVDB (no adaptivity: uniform quads, split along the shorter diagonal), in
// the body frame. Closed and outward-oriented; normals computed.
Mesh isoSurface(const Volume& volume, PhantomObject object, int supersample = 1);

// OpenMesh's Decimater to `targetTriangles`: quadric error as the priority; normal
// flipping (no face turns by 90 degrees or more), normal deviation (60 degrees at most
// from the original normals) and aspect ratio (8 at most) as constraints, the last two
// loosened in steps only where the target cannot be reached otherwise; a collapse that would make
// the mesh non-manifold is never taken, so a closed mesh stays closed. A closed piece keeps 4
// triangles at least. Normals recomputed.
Mesh decimate(const Mesh& mesh, uint64_t targetTriangles);

// Loop subdivision (OpenMesh): each step makes 4 triangles of one.
Mesh subdivide(const Mesh& mesh, int steps);

} // namespace scene
