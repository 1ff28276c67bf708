// raster_bench: frame times of the rasteriser per scene, ISA and thread count.
//
//   build/release/bench/raster_bench [--mesh FILE] [--frames N] [--quick]
//
// Scenes, all at 1024 x 768 in the default site (keystone exact) and placed on the
// window by scene::placeOnWindow: subdivided spheres of 20k to 5.2M triangles, Lambert
// shaded, depth tested, back faces culled; a mesh file if given; and "large": 32 full-screen quads
// at increasing depth drawn far to near, so every fragment passes the depth test and is shaded (the
// pixel rate). Each configuration: 2 warm-up frames, then N timed frames (default 9); prints the
// median, min and max, million triangles per second (submitted triangles / median) and million
// pixels per second (shaded fragments / median). Configurations are interleaved round by round so
// that machine drift hits all alike.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <projection/site.h>
#include <raster/pipeline.h>
#include <scene/mesh.h>

namespace {

struct Scene {
  std::string name;
  scene::Mesh mesh;
  std::vector<raster::DrawCall> draws;
  uint64_t triangles = 0;
};

Scene meshScene(std::string name, scene::Mesh mesh, const projection::SiteProjection& sp) {
  Scene s{std::move(name), std::move(mesh), {}, 0};
  raster::DrawCall d;
  d.positions = s.mesh.positions;
  d.normals = s.mesh.normals;
  d.indices = s.mesh.indices;
  const glm::dmat4 worldFromObject = scene::placeOnWindow(s.mesh, sp.viewing);
  d.clipFromObject = sp.clipFromWorld * worldFromObject;
  d.eyeFromObject = sp.viewing.viewFromWorld * worldFromObject;
  d.state.shading = raster::Shading::Lambert;
  d.state.color = glm::vec4(0.87f, 0.80f, 0.68f, 1.0f);
  d.state.lightDirection = glm::vec3(0.2f, -0.4f, 1.0f);
  d.state.cullBackFaces = true; // closed meshes
  s.draws.push_back(d);
  s.triangles = s.mesh.triangles();
  return s;
}

// 32 quads covering the whole target, NDC z from 0.9 down to -0.9: far to near.
Scene largeScene() {
  Scene s;
  s.name = "large (32 full-screen quads)";
  for (int q = 0; q < 32; ++q) {
    const float z = 0.9f - 1.8f * static_cast<float>(q) / 31.0f;
    const uint32_t b = static_cast<uint32_t>(s.mesh.positions.size());
    s.mesh.positions.insert(
        s.mesh.positions.end(),
        {{-1.1f, -1.1f, z}, {1.1f, -1.1f, z}, {1.1f, 1.1f, z}, {-1.1f, 1.1f, z}});
    s.mesh.normals.insert(s.mesh.normals.end(), 4, glm::vec3(0.0f, 0.0f, 1.0f));
    s.mesh.indices.insert(s.mesh.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
  }
  raster::DrawCall d;
  d.positions = s.mesh.positions;
  d.normals = s.mesh.normals;
  d.indices = s.mesh.indices;
  d.state.shading = raster::Shading::Lambert;
  d.state.lightDirection = glm::vec3(0.3f, 0.2f, 1.0f);
  s.draws.push_back(d);
  s.triangles = s.mesh.triangles();
  return s;
}

struct Config {
  const Scene* scene;
  raster::Isa isa;
  int threads;
  raster::Rasterizer rasterizer; // kept, as an application keeps it, with its buffers
  std::vector<double> ms;
  uint64_t fragments = 0;
  raster::StageTimes stages; // of the last frame
};

} // namespace

int main(int argc, char** argv) {
  std::string meshPath;
  int frames = 9;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--mesh") && i + 1 < argc)
      meshPath = argv[++i];
    else if (!std::strcmp(argv[i], "--frames") && i + 1 < argc)
      frames = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else {
      std::fprintf(stderr, "usage: raster_bench [--mesh FILE] [--frames N] [--quick]\n");
      return 2;
    }
  }
  const int W = 1024, H = 768;
  const projection::SiteProjection sp = projection::projectSite(projection::defaultSite());
  std::vector<Scene> scenes;
  for (int sub : quick ? std::vector<int>{5} : std::vector<int>{5, 7, 8, 9})
    scenes.push_back(
        meshScene("sphere " + std::to_string(20 << (2 * sub)), scene::icosphere(sub), sp));
  if (!meshPath.empty())
    scenes.push_back(meshScene(meshPath, scene::loadMesh(meshPath), sp));
  scenes.push_back(largeScene());

  std::vector<Config> configs;
  for (const Scene& s : scenes)
    for (raster::Isa isa : raster::supportedIsas())
      for (int threads : {1, 2})
        if (!quick || isa == raster::bestIsa())
          configs.push_back(
              {&s, isa, threads, raster::Rasterizer({.isa = isa, .threads = threads}), {}, 0, {}});

  raster::Framebuffer fb(W, H);
  auto frame = [&](Config& c) {
    fb.clear();
    const auto t0 = std::chrono::steady_clock::now();
    const raster::FrameStats st = c.rasterizer.draw(fb, c.scene->draws);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    c.fragments = st.pixelsShaded;
    c.stages = st.ms;
    return ms;
  };
  for (int warm = 0; warm < 2; ++warm)
    for (Config& c : configs)
      frame(c);
  for (int f = 0; f < frames; ++f)
    for (Config& c : configs)
      c.ms.push_back(frame(c));

  std::printf("%-30s %-7s %7s %9s %9s %9s %9s %9s   stages of the last frame, ms: vertex "
              "clip+setup+bin raster\n",
              "scene", "isa", "threads", "median ms", "min ms", "max ms", "Mtri/s", "Mpix/s");
  for (Config& c : configs) {
    std::sort(c.ms.begin(), c.ms.end());
    const double med = c.ms[c.ms.size() / 2];
    std::printf("%-30s %-7s %7d %9.2f %9.2f %9.2f %9.1f %9.1f   %.2f %.2f %.2f\n",
                c.scene->name.c_str(), std::string(raster::toString(c.isa)).c_str(), c.threads, med,
                c.ms.front(), c.ms.back(), static_cast<double>(c.scene->triangles) / med / 1e3,
                static_cast<double>(c.fragments) / med / 1e3, c.stages.vertex,
                c.stages.clipSetupBin, c.stages.rasterize);
  }
  return 0;
}
