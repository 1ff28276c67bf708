#include "phantom.h"

#include <chrono>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <projection/errors.h>
#include <scene/image_io.h>
#include <scene/phantom.h>
#include <scene/photographs.h>
#include <scene/surfaces.h>
#include <scene/volume.h>

#include "outputs.h"

namespace rtb {
namespace {

void writeOff(const std::string& path, const scene::Mesh& m) {
  std::ofstream o(path);
  o << "OFF\n" << m.positions.size() << " " << m.triangles() << " 0\n";
  for (const glm::vec3& p : m.positions)
    o << fmt::format("{:.7g} {:.7g} {:.7g}\n", p.x, p.y, p.z);
  for (size_t t = 0; t < m.indices.size(); t += 3)
    o << "3 " << m.indices[t] << " " << m.indices[t + 1] << " " << m.indices[t + 2] << "\n";
  if (!o)
    throw std::runtime_error(path + ": cannot be written");
}

} // namespace

PhantomResult runPhantom(const PhantomRequest& req) {
  checkOutputDirectory(req.out);
  Outputs outputs(req.out);
  const auto t0 = std::chrono::steady_clock::now();
  scene::Volume volume;
  if (req.volume.empty()) {
    volume = scene::makeScan();
  } else {
    volume = scene::readLabelVolume(req.volume);
    scene::checkVolume(volume, req.volume);
  }
  const double scanS = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  scene::PhantomReport report;
  report.scanSeconds = scanS;
  const auto t1 = std::chrono::steady_clock::now();
  const scene::Phantom ph = scene::buildPhantom(volume, req.triangles, &report);
  const double buildS =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();

  if (req.volume.empty()) {
    scene::writeDensities(volume, outputs.temp("volume.nrrd"));
    scene::writeLabels(volume, outputs.temp("labels.seg.nrrd"));
  }
  nlohmann::ordered_json j;
  j["volume"] = req.volume.empty() ? "the scan (volume.nrrd, labels.seg.nrrd)" : req.volume;
  j["grid"] = {volume.dims.x, volume.dims.y, volume.dims.z};
  j["scan_s"] = scanS;
  j["build_s"] = buildS;
  std::string summary = fmt::format("rtb phantom: {}x{}x{} voxels ({:.2f} s), surfaces and "
                                    "decimation {:.2f} s\n",
                                    volume.dims.x, volume.dims.y, volume.dims.z, scanS, buildS);
  for (const scene::PhantomObjectInfo& info : scene::phantomObjects()) {
    const size_t o = static_cast<size_t>(info.object);
    writeOff(outputs.temp(std::string(info.name) + ".off"), ph.meshes[o]);
    j["objects"].push_back({{"name", info.name},
                            {"table1", info.paperTriangles},
                            {"triangles", ph.meshes[o].triangles()},
                            {"surface_triangles", report.fullTriangles[o]},
                            {"supersample", report.supersample[o]},
                            {"subdivisions", report.subdivisions[o]}});
    summary += fmt::format(
        "  {:<10} {:>7} triangles (Table 1: {:>6}) from {:>8} (x{} finer{})\n", info.name,
        ph.meshes[o].triangles(), info.paperTriangles, report.fullTriangles[o],
        report.supersample[o],
        report.subdivisions[o] ? fmt::format(", {} Loop steps", report.subdivisions[o]) : "");
  }
  // The photographs: the composite, each picture alone, and their cameras.
  auto rgbaOf = [&](int x0, int yTop, int w, int h) { // rows bottom-up, as image_io takes them
    std::vector<uint8_t> rgba(size_t(w) * h * 4);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int row = scene::kCompositeSize - 1 - (yTop + (h - 1 - y));
        const uint32_t t = ph.photographs[size_t(row) * scene::kCompositeSize + x0 + x];
        for (int k = 0; k < 4; ++k)
          rgba[(size_t(y) * w + x) * 4 + k] = static_cast<uint8_t>(t >> (8 * k));
      }
    return rgba;
  };
  const int n = scene::kCompositeSize;
  scene::writeRgba8(outputs.temp("photographs.png"), n, n, rgbaOf(0, 0, n, n));
  for (const scene::PhotoCamera& c : scene::photoCameras())
    scene::writeRgba8(outputs.temp("photograph_" + c.name + ".png"), c.rect.z, c.rect.w,
                      rgbaOf(c.rect.x, c.rect.y, c.rect.z, c.rect.w));
  std::ofstream(outputs.temp("cameras.toml")) << scene::camerasToml(scene::photoCameras());
  j["surfaces_thread_s"] = report.surfaceSeconds; // summed over the objects' threads
  j["decimation_thread_s"] = report.decimateSeconds;
  j["photographs_s"] = report.photographSeconds;
  j["chain_s"] = report.chainSeconds;
  j["chain_collapses"] = ph.linenChain.collapses.size();
  j["triangles"] = ph.triangles();
  summary += fmt::format("  total      {:>7} triangles (budget {})", ph.triangles(), req.triangles);
  std::ofstream(outputs.temp("phantom.json")) << j.dump(2) << "\n";
  outputs.commit();
  return {summary};
}

} // namespace rtb
