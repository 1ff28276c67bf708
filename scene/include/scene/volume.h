// Labelled CT volumes: the synthetic scan of the mummy (paper section 2), and the files
// it is written to and read from (NRRD, through Teem's nrrd library).
//
// A volume is a grid of voxels with a density in Hounsfield units and a label each. Its
// axes are those of an axial CT series: i runs to the body's left (+x of the body frame),
// j to the back (-z) and k to the head (+y), so that each k is one axial slice. Labels
// 1 to 11 are the Table 1 objects in their order (skull ... linen), 12 the body's other
// contents (dried tissue, cavities), 0 the air around it.
//
// Files: the densities as volume.nrrd (short, Hounsfield units), the labels as
// labels.seg.nrrd (uchar), both gzip-encoded, with "space: left-posterior-superior",
// space directions and origin in millimetres; the labels carry 3D Slicer's segmentation
// fields (Segment<N>_Name, _LabelValue, _Layer, _Color, ...) so that Slicer, ITK-SNAP
// or any NRRD reader shows them by name (docs/scene.md, "The scan").
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace scene {

inline constexpr uint8_t kLabelAir = 0;
inline constexpr uint8_t kLabelTissue = 12; // inside the skin, not one of Table 1's objects

struct Segment {
  std::string name; // a Table 1 name ("skull", ..., "linen") or "tissue"
  uint8_t label = 0;
  glm::vec3 color{1.0f}; // in [0, 1], for viewers
};

struct Volume {
  glm::ivec3 dims{0};
  // Voxel centre (i, j, k, 1) -> body frame (metres).
  glm::dmat4 bodyFromIndex{1.0};
  std::vector<int16_t> hu;     // dims.x * dims.y * dims.z, i fastest; empty if not known
  std::vector<uint8_t> labels; // the same layout
  std::vector<Segment> segments;
  size_t voxels() const { return size_t(dims.x) * size_t(dims.y) * size_t(dims.z); }
  size_t index(int i, int j, int k) const {
    return (size_t(k) * size_t(dims.y) + size_t(j)) * size_t(dims.x) + size_t(i);
  }
};

// The synthetic scan. Defaults: the paper's 128 x 128 x 488 grid (its 976 slices of 1 mm
// resampled to 2 mm); the in-plane field of view covers the wrapped body.
struct ScanParameters {
  glm::ivec3 dims{128, 128, 488};
  double fieldOfViewM = 0.44; // in-plane (i and j), metres: 3.44 mm pixels
  double lengthM = 1.12;      // along k: 2.3 mm slices
  uint32_t noiseSeed = 20020; // the scanner noise (a few Hounsfield units)
};
// Raised whenever the scan or the surfaces built from it change: part of the cache key.
inline constexpr int kScanVersion = 2;

// The child mummy in today's body frame (scene/phantom.h), deterministic for the
// parameters: skull with orbits and jaw, 24 vertebrae, sacrum and hip bones, 12 pairs of
// ribs with sternum and clavicles, arms, thighs, knee caps, shins and feet, liver, heart,
// dried skin with a face, and the linen in two criss-crossed layers of bands, thicker over
// the face and the feet. Throws std::invalid_argument for a grid under 16 or over 1024
// voxels a side.
Volume makeScan(const ScanParameters& parameters = {});

// Write the densities (short, Hounsfield units) or the labels (uchar, with the segment
// fields) as a gzip-encoded NRRD file. Throws std::runtime_error if it cannot be written.
void writeDensities(const Volume& volume, const std::filesystem::path& path);
void writeLabels(const Volume& volume, const std::filesystem::path& path);

// Reads a labelled volume: a NRRD file (attached header, 3 dimensions, an integer type,
// space directions or spacings) with the segmentation fields above naming at least the
// 11 Table 1 objects. Throws projection::InputError naming the file and what is wrong:
// not a NRRD file, a header Teem cannot read, a wrong dimension or type, more than
// kMaxVolumeVoxels voxels, no labels named, a Table 1 object without a label, a label
// without voxels.
// A header naming a detached data file is refused: only what is in the file is read.
inline constexpr size_t kMaxVolumeVoxels = size_t(1) << 28;
inline constexpr size_t kMaxVolumeFileBytes = size_t(1) << 31;
Volume readLabelVolume(const std::string& path);
// The same on the file's bytes (`name` is used in errors).
Volume parseLabelVolume(std::string bytes, const std::string& name);

} // namespace scene
