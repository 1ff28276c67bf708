// The layered mummy phantom: a deterministic stand-in for the CT models of Table 1 of
// the paper (11 objects, 124,355 triangles), with its materials, peeling planes,
// turntable and pop-up animation (section 3.3).
//
// Body frame (metres): y along the body axis (feet at -0.5, top of the head at +0.5,
// about 1 m: a child of four), x lateral, z anterior; the body lies on its back, the
// back at z = 0. Every object is closed and consistently oriented (outward normals).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include <projection/viewing.h>
#include <scene/lod.h>
#include <scene/mesh.h>
#include <scene/photographs.h>
#include <scene/volume.h>

namespace scene {

// Table 1, in its order.
enum class PhantomObject {
  Skull,
  Arms,
  LegUpper,
  Knee,
  LegLower,
  Chest,
  Spine,
  Liver,
  Heart,
  Skin,
  Linen
};
inline constexpr int kPhantomObjects = 11;
inline constexpr uint64_t kPaperTriangles = 124355;
// The phantom budgets accepted (phantom_triangles, rtb --triangles). Under 2000 the
// objects' pieces (24 vertebrae, 24 ribs, ...) cannot all be made small enough; 2^24
// triangles take minutes to build and about 2.7 GB to draw.
inline constexpr uint64_t kMinPhantomTriangles = 2000;
inline constexpr uint64_t kMaxPhantomTriangles = uint64_t(1) << 24;

struct Material {
  std::string_view name;
  glm::vec4 color;    // in [0, 1]
  bool woven = false; // the linen's texture (wovenTexture())
};

struct PhantomObjectInfo {
  PhantomObject object;
  std::string_view name;   // as in Table 1, lower case: "skull", "leg_upper", ...
  uint32_t paperTriangles; // Table 1
  int parts;               // closed pieces (two arms, two knees, ...)
  Material material;
};

const std::array<PhantomObjectInfo, kPhantomObjects>& phantomObjects();
std::optional<PhantomObject> parsePhantomObject(std::string_view name);
// The objects' names, comma separated, in Table 1's order (for error messages).
std::string phantomObjectNames();

struct Phantom {
  uint64_t budget = 0;                      // the totalTriangles it was built for
  std::array<Mesh, kPhantomObjects> meshes; // indexed by PhantomObject
  // The outer layer as it is drawn textured: the linen's vertices split between the
  // photographs' views (scene/photographs.h), texture coordinates into `photographs`.
  TexturedMesh linenTextured;
  std::vector<uint32_t> photographs; // the composite: kCompositeSize^2, packRgba8, bottom-up
  std::vector<uint8_t> silhouettes;  // the composite's mask: 1 inside a silhouette (no gutter)
  std::vector<uint16_t> silhouetteSamples; // the same at 4 x 4 samples a texel (calibration.h)
  // The outer layer's progressive chain (scene/lod.h) down to kSmallestLevel of it, on
  // meshes[Linen]: what adaptive detail chooses its level from.
  ProgressiveChain linenChain;
  const Mesh& operator[](PhantomObject o) const { return meshes[static_cast<size_t>(o)]; }
  uint64_t triangles() const;
};

// What building the phantom took and made.
struct PhantomReport {
  bool fromCache = false;
  double scanSeconds = 0, surfaceSeconds = 0, decimateSeconds = 0; // seconds of work, summed
  double photographSeconds = 0;
  double chainSeconds = 0;                               // recording the linen's progressive chain
  std::array<uint64_t, kPhantomObjects> fullTriangles{}; // the surfaces before decimation
  std::array<int, kPhantomObjects> supersample{};        // how much finer than the voxels
  std::array<int, kPhantomObjects> subdivisions{};       // Loop steps before decimation
};

// The phantom from a labelled volume (scene/volume.h): per object, the iso-surface of
// its region (scene/surfaces.h), fine enough (supersampled up to 4 times, then Loop
// subdivided) to be at least 3 times its budget where it can, decimated to its share of
// `totalTriangles` in the proportions of Table 1. At the paper's budget every object is
// within 1 % of its count (closed meshes have an even number of triangles; a closed
// piece keeps 4 at least). Throws std::runtime_error where OpenMesh refuses a face.
Phantom buildPhantom(const Volume& volume, uint64_t totalTriangles,
                     PhantomReport* report = nullptr);

// buildPhantom(makeScan(), totalTriangles), through the cache: a file per budget in
// phantomCacheDir(), keyed by kScanVersion, the scan's grid and the budget; built and
// written there when it is missing or does not check (docs/scene.md).
Phantom makePhantom(uint64_t totalTriangles = kPaperTriangles, PhantomReport* report = nullptr);

// The outer layer the photographs were taken of: the linen's surface before decimation,
// as buildPhantom(makeScan(), totalTriangles) makes it (seconds: the scan and one
// iso-surface). What calibration fits the cameras with.
Mesh photographedOuterLayer(uint64_t totalTriangles = kPaperTriangles);

// $RTB_CACHE_DIR (set and empty: no cache), else $XDG_CACHE_HOME/rtb, else ~/.cache/rtb.
std::filesystem::path phantomCacheDir();

// The linen's woven texture, RGBA8 packed as raster::packRgba8, rows bottom-up.
std::vector<uint32_t> wovenTexture(int size = 256);

// The state of the model in section 3.3.
struct PhantomPose {
  // Transversal peel plane per object: fraction of the object's extent along the body
  // axis that is peeled away from the feet end (0: all shown, 1: none, 0.5: cut at the
  // midpoint of its extent).
  std::array<double, kPhantomObjects> peel{};
  // The lateral plane that cuts linen and skin together: fraction of the linen's lateral
  // extent peeled away from the -x side.
  double lateral = 0.0;
  double turntableDeg = 0.0; // about the table normal through the window centre
  std::optional<PhantomObject> popup;
  double popupT = 0.0; // 0: in place; 1: lifted to the window plane and enlarged 1.5 x
};

// Clip planes (body frame, keep dot(plane, p) >= 0) for an object in a pose. The planes
// are fixed in the body frame, so they turn with the model.
std::vector<glm::dvec4> peelPlanes(const Phantom& phantom, PhantomObject object,
                                   const PhantomPose& pose);

// worldFromBody for the phantom lying in the window: body axis along u, x along h, z along
// n, centred on the window centre, its highest point (the linen) just under the window
// plane, then turned by the turntable angle about n through the window centre.
glm::dmat4 placePhantom(const Phantom& phantom, const projection::Viewing& window,
                        double turntableDeg);

// The extra transform of a popped-up object (body frame): lifted along z so that at t = 1
// its top reaches the linen's top, and enlarged about its centre by 1 + 0.5 t.
glm::dmat4 popupTransform(const Phantom& phantom, PhantomObject object, double t);

} // namespace scene
