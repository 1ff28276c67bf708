// libFuzzer target for the strict mesh readers (OFF, OBJ, PLY, STL). The first byte picks
// the format; the rest is the file. Bad input must come out as projection::InputError and
// nothing else: any crash, sanitizer report, other exception, or a mesh with an index out
// of range or a coordinate that is not finite and bounded is a bug.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <projection/errors.h>
#include <scene/mesh.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0)
    return 0;
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    scene::Mesh m;
    switch (data[0] & 3) {
    case 0:
      m = scene::parseOff(bytes, "fuzz.off");
      break;
    case 1:
      m = scene::parseObj(bytes, "fuzz.obj");
      break;
    case 2:
      m = scene::parsePly(bytes, "fuzz.ply");
      break;
    default:
      m = scene::parseStl(bytes, "fuzz.stl");
      break;
    }
    if (m.indices.empty() || m.indices.size() % 3 != 0)
      std::abort();
    for (uint32_t i : m.indices)
      if (i >= m.positions.size())
        std::abort();
    for (const auto& p : m.positions)
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(p[k]) || std::abs(p[k]) > scene::kMaxCoordinate)
          std::abort();
  } catch (const projection::InputError& e) {
    for (const char* c = e.what(); *c; ++c) // one printable line
      if (static_cast<unsigned char>(*c) < 0x20)
        std::abort();
  }
  return 0;
}
