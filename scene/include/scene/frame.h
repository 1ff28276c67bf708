// One frame to draw: a scene instanced in a site at an image size, with its light and the
// table top. What `rtb render` draws and what the oracles of reference/ draw. Everything
// here comes from the scene and the projection library's public values; each renderer
// builds its own transforms and planes from it, so that no renderer sees another's
// intermediate results.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include <projection/site.h>
#include <raster/draw.h>
#include <raster/pipeline.h>
#include <scene/instance.h>
#include <scene/lod.h>
#include <scene/scene_file.h>

namespace scene {

struct FrameItem {
  std::string name;
  const Mesh* mesh = nullptr;
  const std::vector<glm::vec2>* uvs = nullptr; // texture coordinates (textured items)
  glm::dmat4 worldFromObject{1.0};
  glm::vec4 color{1.0f};
  raster::Shading shading = raster::Shading::Lambert; // Flat, Lambert or Textured
  // Drawn before everything else and writing no depth, so that whatever is drawn later
  // covers it: the table top. At most one background item, the first.
  bool background = false;
  // Blended over what is drawn before it (raster::Blend): writes no depth and no primitive
  // id (particles). The oracles' coverage is of the opaque items; a blended item's edges
  // and depth ties make pixels partial (reference/compare.h).
  raster::Blend blend = raster::Blend::None;
  bool cullBackFaces = false;      // a closed mesh: its back faces are never visible
  std::vector<glm::dvec4> planes;  // user clip planes in the object's frame, keep dot >= 0
  glm::dvec3 lightObject{0, 0, 1}; // unit, towards the light, in the object's frame
  uint32_t primitiveBase = 0;      // primitive id of the item's first triangle
};

struct FrameSpec {
  projection::SiteProjection site;
  std::string sceneFile;
  int width = 0, height = 0;
  float ambient = 0.2f;
  glm::dvec3 lightWorld{0, 0, 1}; // unit, towards the light
  bool colorWrites = true;        // false: depth only (a benchmark feature)
  std::vector<FrameItem> items;   // in drawing order
  // What the items point into.
  std::shared_ptr<const SceneInstance> instance;
  std::shared_ptr<const Mesh> table;
  std::shared_ptr<const raster::Texture> texture; // of the Textured items (the woven linen)
  std::vector<std::shared_ptr<const void>> owned; // what addMesh, setOuterLayer, ... added
  std::optional<LodChoice> lod;                   // what adaptOuterLayer chose

  uint32_t primitives() const; // the number of triangles of all items
  // The item whose primitive ids hold `prim`, or nullptr.
  const FrameItem* itemOf(uint32_t prim) const;
};

// The frame of `scene` in `site`; width 0 takes the projector's resolution (1024 x 768
// without a projector). The table top is the first item: the window, 1 mm under its
// plane, dark, a background. Throws projection::InputError for what cannot be drawn.
FrameSpec describeFrame(const Scene& scene, const projection::Site& site, int width = 0,
                        int height = 0);

// The same frame in another site with the same window (another eye, another keystone):
// the meshes stay where they are.
FrameSpec withSite(const FrameSpec& frame, const projection::Site& site);

// The frame's phantom items moved to `pose` (peel fractions, lateral plane, turntable,
// pop-up): their transforms and clip planes as describeFrame gives them for `scene` in that
// pose. `scene` is the one the frame was described from (its items in its order, after the
// table top). Cheap: nothing is built. Throws std::invalid_argument for a frame of another
// scene.
void applyPose(FrameSpec& frame, const Scene& scene, const PhantomPose& pose);

// Adds a mesh of the caller's (a generated sphere, say), placed on the window as a mesh file
// is (scene::placeOnWindow), Lambert shaded in `color`, after the other items.
void addMesh(FrameSpec& frame, Mesh mesh, std::string name, glm::vec4 color);

// Gives every non-background item without texture coordinates a planar mapping (object x
// and y over its bounds, 4 repeats) and makes every mesh item Textured with the woven
// texture (a benchmark feature).
void texturizeAll(FrameSpec& frame);

// The phantom's linen in the frame at `triangles` (scene/lod.h: the chain's level,
// re-projected; the full mesh at its own count). Throws std::invalid_argument for a frame
// without the phantom's linen or a count above the full mesh.
void setOuterLayer(FrameSpec& frame, uint64_t triangles);
// The linen's count in the frame (0: no phantom linen).
uint64_t outerLayerTriangles(const FrameSpec& frame);

// Adaptive start-up (paper section 3.2): the whole frame timed by our rasteriser with the
// linen at each level of lodLadder (a warm-up frame, then the median of `frames`), the
// level chosen by chooseLod, set in the frame and recorded in frame.lod.
LodChoice adaptOuterLayer(FrameSpec& frame, double targetFps,
                          const raster::RasterOptions& options = {}, int frames = 5);

// Our rasteriser's draw calls for the frame: clipFromObject = keystone * frustum * T *
// model, planes given GL-style under the modelview T * model.
std::vector<raster::DrawCall> drawCalls(const FrameSpec& frame);

} // namespace scene
