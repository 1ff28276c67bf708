// libFuzzer target for scene files: every scene the parser accepts is within the bounds
// (docs/conventions.md) and comes back the same from writeScene; everything else is one
// printable InputError.
#include <cstdint>
#include <cstdlib>
#include <string>

#include <projection/errors.h>
#include <scene/scene_file.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const scene::Scene s = scene::parseScene(text, "fuzz.toml");
    if (s.meshes.empty() || s.meshes.size() > scene::kMaxSceneMeshes ||
        s.phantomTriangles < scene::kMinPhantomTriangles ||
        s.phantomTriangles > scene::kMaxPhantomTriangles)
      std::abort();
    if (!scene::parseScene(scene::writeScene(s), "fuzz.toml").sameContent(s))
      std::abort(); // the written scene reads back differently
  } catch (const projection::InputError& e) {
    for (const char* c = e.what(); *c; ++c)
      if (static_cast<unsigned char>(*c) < 0x20)
        std::abort();
  }
  return 0;
}
