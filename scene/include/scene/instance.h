// A scene made concrete for a site: the meshes loaded or generated, each with its
// transform, colour, texture and clip planes. What the rasteriser and the oracles draw.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include <projection/viewing.h>
#include <scene/mesh.h>
#include <scene/phantom.h>
#include <scene/scene_file.h>

namespace scene {

struct DrawItem {
  std::string name;
  const Mesh* mesh = nullptr;
  const std::vector<glm::vec2>* uvs = nullptr; // set for the woven texture
  glm::dmat4 worldFromObject{1.0};
  glm::vec4 color{1.0f};
  bool woven = false;             // textured with wovenTexture()
  std::vector<glm::dvec4> planes; // clip planes in the object's frame, keep dot >= 0
};

struct SceneInstance {
  std::unique_ptr<Phantom> phantom; // when a mesh is a phantom object
  // The linen drawn at the scene's lod_triangles (re-projected, scene/lod.h); null for
  // the full mesh.
  std::unique_ptr<TexturedMesh> outerLayer;
  std::vector<std::unique_ptr<Mesh>> files;
  std::vector<DrawItem> items; // in the scene's order
};

// Loads the scene's mesh files (resolved against the scene file's folder) and builds the
// draw items; the phantom's linen at the scene's lod_triangles (re-projected). Throws
// projection::InputError naming the scene file and the mesh entry (or the mesh file, or
// lod_triangles) for what cannot be drawn.
SceneInstance instantiate(const Scene& scene, const projection::Viewing& window);

// The pose a scene describes: its peel fractions, lateral plane, turntable and pop-up.
PhantomPose poseOf(const Scene& scene);

// Where a phantom object of the scene lies in a pose, and its clip planes (object frame):
// what instantiate gives its item.
struct Placement {
  glm::dmat4 worldFromObject{1.0};
  std::vector<glm::dvec4> planes;
};
Placement placeObject(const Phantom& phantom, const projection::Viewing& window,
                      const SceneMesh& mesh, const PhantomPose& pose);

// A rotation by `degrees` about the window normal through the window centre.
glm::dmat4 turntable(const projection::Viewing& window, double degrees);

} // namespace scene
