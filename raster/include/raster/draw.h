// What the rasteriser draws: draw calls (geometry, matrix, clip planes, state) and
// textures. The rasteriser knows matrices, planes and buffers; nothing of sites or meshes.
//
// Conventions: column vectors; clip = clipFromObject * (p, 1); the clip volume is
// -w <= x, y, z <= w (OpenGL). User clip planes keep dot(plane, p) >= 0, GL semantics:
// see specifyClipPlane. Front faces wind counter-clockwise in window coordinates.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace raster {

inline constexpr int kMaxClipPlanes = 8;

enum class DepthFunc { Never, Less, Equal, LessEqual, Greater, NotEqual, GreaterEqual, Always };

enum class Shading {
  Flat,     // the draw's colour
  Gouraud,  // per-vertex colours, interpolated perspective-correctly
  Lambert,  // the draw's colour (or vertex colours if given) * (ambient + (1 - ambient) max(0, n .
            // l)), n the interpolated, normalised vertex normal
  Textured, // texture * the draw's colour, times the Lambert term when normals are given
};

// How a fragment's colour meets the pixel's (GL's glBlendFunc, on every channel alike, the
// results rounded to RGBA8 and clamped): None writes it; Alpha is (SRC_ALPHA,
// ONE_MINUS_SRC_ALPHA), src a + dst (1 - a); Additive is (SRC_ALPHA, ONE), src a + dst. a is
// the fragment's alpha after shading, as stored in RGBA8 (its byte / 255). A blended
// fragment leaves the primitive id to the surface behind it.
enum class Blend { None, Alpha, Additive };

enum class TextureFilter { Nearest, Bilinear };
enum class TextureWrap { Repeat, ClampToEdge };

// An RGBA8 texture with its mip chain. Sizes must be powers of two.
struct Texture {
  struct Level {
    int width = 0, height = 0;
    std::vector<uint32_t> texels; // packRgba8, rows bottom-up (t = 0 is the first row)
  };
  std::vector<Level> levels;
  TextureFilter filter = TextureFilter::Bilinear;
  TextureWrap wrap = TextureWrap::Repeat;
  bool mipmapped = true;
  // All levels' texels back to back, and where each level starts: what the kernels read.
  std::vector<uint32_t> packed;
  std::vector<int32_t> levelOffsets;

  // Builds level 0 from `texels` and, if mipmapped, the chain down to 1 x 1 by 2 x 2 box
  // filtering. Throws std::invalid_argument for sizes that are not powers of two.
  static Texture fromRgba8(int width, int height, std::vector<uint32_t> texels,
                           bool mipmapped = true);
};

struct DrawState {
  bool depthTest = true;
  DepthFunc depthFunc = DepthFunc::Less;
  bool depthWrite = true;
  bool colorWrite = true;
  Blend blend = Blend::None;
  bool cullBackFaces = false;
  Shading shading = Shading::Flat;
  glm::vec4 color{1.0f};             // in [0, 1]
  glm::vec3 lightDirection{0, 0, 1}; // towards the light, in object space (normalised here)
  float ambient = 0.2f;
  const Texture* texture = nullptr; // Textured only
};

struct DrawCall {
  std::span<const glm::vec3> positions;
  std::span<const glm::vec3> normals; // empty, or one per position
  std::span<const glm::vec4> colors;  // empty, or one per position
  std::span<const glm::vec2> uvs;     // empty, or one per position
  std::span<const uint32_t> indices;  // three per triangle
  glm::dmat4 clipFromObject{1.0};     // keystone * frustum * view * model
  // The space the clip planes are given in (GL's eye space): eyeFromObject is the
  // modelview current when drawing. Planes are evaluated as dot(plane * eyeFromObject, p).
  glm::dmat4 eyeFromObject{1.0};
  std::array<glm::dvec4, kMaxClipPlanes> clipPlanes{};
  uint32_t clipPlaneMask = 0; // bit i enables clipPlanes[i]
  DrawState state;
  uint32_t primitiveBase = 0; // added to the triangle index to make the primitive id
};

// GL's glClipPlane: a plane given in the object space of `modelview` is stored in eye
// space as plane * modelview^-1, fixed at the time of the call.
glm::dvec4 specifyClipPlane(const glm::dvec4& plane, const glm::dmat4& modelview);

} // namespace raster
