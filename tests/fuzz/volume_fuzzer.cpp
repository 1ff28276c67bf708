// libFuzzer target for the labelled-volume reader (NRRD through Teem) and its checks.
// Bad input must come out as projection::InputError and nothing else: any crash,
// sanitizer report or other exception is a bug, and so is an accepted volume whose
// labels do not fill its grid.
#include <cstdint>
#include <cstdlib>
#include <string>

#include <projection/errors.h>
#include <scene/surfaces.h>
#include <scene/volume.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const scene::Volume v = scene::parseLabelVolume(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz.nrrd");
    if (v.labels.size() != v.voxels() || v.segments.empty())
      std::abort();
    scene::checkVolume(v, "fuzz.nrrd");
  } catch (const projection::InputError&) {
  }
  return 0;
}
