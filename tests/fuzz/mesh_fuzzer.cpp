// libFuzzer target for the mesh loading path (the strict OFF and OBJ readers).
// The first byte picks the format; the rest is the file. Bad input must come out as
// projection::InputError and nothing else: any crash, sanitizer report, other
// exception or mesh with an index out of range is a bug.
#include <cstdint>
#include <cstdlib>
#include <string>

#include <projection/errors.h>
#include <scene/mesh.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0)
    return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const scene::Mesh m =
        (data[0] & 1) ? scene::parseObj(text, "fuzz.obj") : scene::parseOff(text, "fuzz.off");
    if (m.indices.empty() || m.indices.size() % 3 != 0)
      std::abort();
    for (uint32_t i : m.indices)
      if (i >= m.positions.size())
        std::abort();
  } catch (const projection::InputError&) {
  }
  return 0;
}
