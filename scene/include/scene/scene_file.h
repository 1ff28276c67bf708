// Scene files (TOML): what to draw in a site.
//
//   site = "../sites/gustavianum.toml"   # optional; relative to the scene file; default built-in
//   turntable_deg = 0.0                   # about the table normal through the window centre
//   lateral = 0.0                         # the lateral plane through linen and skin, in [0, 1]
//   phantom_triangles = 124355            # budget of the phantom the phantom meshes come from
//   lod_triangles = 20000                 # the outer layer (linen) at this level of detail
//   target_fps = 23                       # or: the level chosen for this frame rate at start-up
//   [popup]                               # optional
//   object = "liver"                      # a phantom object
//   t = 0.5                               # in [0, 1]
//   [[mesh]]                              # one or more
//   phantom = "linen"                     # a phantom object, or:
//   file = "bunny.off"                    # a mesh file (relative to the scene file)
//   material = "linen"                    # bone, ribs, dried_skin, linen, liver, heart
//   color = [0.8, 0.7, 0.6]               # instead of a material
//   texture = "woven"                     # "woven" or "none" (default: the material's)
//   peel = 0.5                            # transversal peel fraction in [0, 1]
//   translate = [0.0, 0.0, 0.0]           # metres along the window's h, u, n, after placement
//   scale = 1.0                           # about the object's own origin, before placement
//
// Phantom objects lie in the window at their real size (scene::placePhantom); mesh files
// are fitted to the window (scene::placeOnWindow). Unknown keys and bad values are
// InputErrors naming the file, line and key.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include <projection/toml_fields.h>
#include <scene/phantom.h>

namespace scene {

// What a scene may ask for (docs/conventions.md, "Bounds"): at most kMaxSceneMeshes
// [[mesh]] tables, and at most kMaxSceneTriangles triangles drawn in all (the phantom's
// objects and mesh files counted once per [[mesh]] that draws them).
inline constexpr size_t kMaxSceneMeshes = 256;
inline constexpr uint64_t kMaxSceneTriangles = uint64_t(1) << 24;
inline constexpr double kMaxTargetFps = 1000.0;

struct SceneMesh {
  std::optional<PhantomObject> phantom;
  std::string file;     // when not a phantom object; as written in the scene file
  std::string material; // empty: the object's own (phantom) or bone (files)
  std::optional<glm::dvec3> color;
  std::string texture; // empty: the material's; "woven" or "none"
  double peel = 0.0;
  glm::dvec3 translate{0.0};
  double scale = 1.0;
  bool operator==(const SceneMesh&) const = default;
};

struct Scene {
  std::string file; // where it was read from (for errors and relative paths)
  std::string site; // as written; empty: the built-in default site
  double turntableDeg = 0.0;
  double lateral = 0.0;
  uint64_t phantomTriangles = kPaperTriangles;
  // Adaptive detail (scene/lod.h): the linen's level, 0 for the full mesh; or the frame
  // rate the level is chosen for at start-up (rtb's commands time it), 0 for none.
  uint64_t lodTriangles = 0;
  double targetFps = 0.0;
  std::optional<PhantomObject> popup;
  double popupT = 0.0;
  std::vector<SceneMesh> meshes;
  projection::FieldLines lines;

  bool sameContent(const Scene& o) const; // all but file and lines
  // A path in the file, resolved against the scene file's folder.
  std::string resolve(const std::string& path) const;
};

// The built-in default: the phantom, every object, the linen peeled to half way.
Scene defaultScene();
// A scene of one mesh file.
Scene meshScene(const std::string& meshFile);

Scene parseScene(std::string_view text, const std::string& file);
Scene loadScene(const std::string& path);
// TOML that parseScene reads back to the same scene.
std::string writeScene(const Scene& scene);

// Named materials: their colours; nullopt for an unknown name.
std::optional<Material> materialNamed(std::string_view name);

} // namespace scene
