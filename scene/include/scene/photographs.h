// The three photographs of the mummy (paper section 3.2, Fig. 2): the full-resolution
// outer layer, coloured by a linen of its own (weave, bands, stains; the face's relief
// shows through the geometry), photographed from three focal points (one frontal, two
// lateral) by our rasteriser and composed into one square texture; and the projective
// texture coordinates that map the composite back onto a (decimated) mesh.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include <scene/mesh.h>

namespace scene {

inline constexpr int kCompositeSize = 1024; // pixels a side
inline constexpr int kPhotoViews = 3;
// The backdrop the mummy was photographed against: what a texel outside every
// silhouette holds (packRgba8).
inline constexpr glm::u8vec3 kPhotoBackground{36, 58, 96};
// The gutter around each silhouette, in texels: as a texture atlas pads its charts, the
// backdrop next to the silhouette takes the colour of the object beside it, so that
// filtering, mipmaps and sub-texel mismatch between a mesh and its photograph do not
// pick up the backdrop; beyond it the backdrop stays (docs/adaptive.md).
inline constexpr int kPhotoGutter = 4;

// A photograph's camera, in the body frame (metres): a pinhole at `focal` looking along
// `direction` with `up` up, a vertical field of view, and the rectangle of the composite
// its picture fills: x, y of its top-left corner and width, height, in pixels from the
// composite's top-left (as image viewers show it). The picture's aspect is the
// rectangle's.
struct PhotoCamera {
  std::string name; // "frontal", "left", "right"
  glm::dvec3 focal, direction, up;
  double fovYDeg = 0.0;
  glm::ivec4 rect{0};
  // Where the picture lies in its rectangle: moved by `shift` (pixels, x right, y down)
  // and magnified by `scale` about the rectangle's centre. The photographs were taken
  // with none (0, 1); a calibration (scene/calibration.h) finds them for a camera file
  // that is off.
  glm::dvec2 shift{0.0};
  double scale = 1.0;
  // OpenGL clip coordinates of the picture from body coordinates (near 0.5 m, far 10 m),
  // the shift and scale included.
  glm::dmat4 clipFromBody() const;
  // Where a body point lands in the composite: texture coordinates (s right, t up, in
  // [0, 1] over the whole composite), the raster's convention.
  glm::dvec2 textureCoordinate(const glm::dvec3& p) const;
  // The same with clipFromBody() given (computed once for many points).
  glm::dvec2 textureCoordinate(const glm::dvec3& p, const glm::dmat4& clipFromBody) const;
};

// The three cameras: 2.2 m from the body, the frontal one above its front (z), the
// lateral ones at its left (+x) and right (-x), the head up in every picture.
const std::array<PhotoCamera, kPhotoViews>& photoCameras();

// The cameras as TOML (docs/scene.md, "The photographs"), and back: three [[view]]
// tables named frontal, left, right in that order, each rectangle within the composite;
// projection::InputError naming the file, line and field otherwise.
std::string camerasToml(const std::array<PhotoCamera, kPhotoViews>& cameras);
std::array<PhotoCamera, kPhotoViews> parseCameras(std::string_view text, const std::string& file);
std::array<PhotoCamera, kPhotoViews> loadCameras(const std::string& path);

// The linen's colour at a body point (linear RGB in [0, 1]): aged linen, the weave of
// its threads, darker band edges, resin stains, the face darker.
glm::dvec3 linenAlbedo(const glm::dvec3& p);

// The composite: kCompositeSize^2 texels (raster::packRgba8, rows bottom-up), each
// picture in its rectangle, the backdrop elsewhere and around each silhouette. `mesh`
// is the full-resolution outer layer (with normals). A picture: our rasteriser finds
// the triangle under each pixel centre; the ray through it gives the point and the
// interpolated normal; colour = linenAlbedo * (0.3 + 0.7 max(0, n . l)), the light
// beside the camera. Then `gutter` rounds of padding in each picture: a backdrop texel
// next to (8-neighbourhood) a texel of the object or of the last round takes their mean
// colour.
// `silhouettes`, when given: the composite's mask (1 where a picture's pixel sees the
// mesh, rows bottom-up), what the cameras are calibrated against.
std::vector<uint32_t> takePhotographs(const Mesh& mesh,
                                      const std::array<PhotoCamera, kPhotoViews>& cameras,
                                      int gutter = kPhotoGutter,
                                      std::vector<uint8_t>* silhouettes = nullptr);

// A mesh textured from the photographs: each triangle takes the view it faces most
// (its normal against the direction from its centroid to each focal point); a vertex
// used by triangles of different views is split, one copy per view, so that every
// triangle samples one photograph. uvs: one per vertex of `mesh`, projected towards the
// focal point of its view.
struct TexturedMesh {
  Mesh mesh;
  std::vector<glm::vec2> uvs;
  std::vector<uint8_t> view;    // per triangle: 0 frontal, 1 left, 2 right
  std::vector<uint32_t> source; // per vertex: the vertex of `mesh` it copies
};
TexturedMesh projectTexture(const Mesh& mesh, const std::array<PhotoCamera, kPhotoViews>& cameras);

} // namespace scene
