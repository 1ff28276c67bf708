// The cross-checks (docs/crosscheck.md): ours against the Embree ray caster and OpenGL
// over a matrix of scenes, eyes, keystone modes and clip planes; the rules can fail.
#include <filesystem>

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <projection/site.h>
#include <reference/compare.h>
#include <reference/embree.h>
#include <reference/gl.h>
#include <rtb/crosscheck.h>
#include <scene/frame.h>
#include <scene/scene_file.h>

namespace fs = std::filesystem;
using namespace reference;

namespace {

enum class View { OnAxis, Oblique, Grazing };

const char* name(View v) {
  return v == View::OnAxis ? "on-axis" : v == View::Oblique ? "oblique" : "grazing";
}

// The default site with another eye and keystone mode (the window stays).
projection::Site siteFor(View view, projection::KeystoneMode mode) {
  projection::Site s = projection::defaultSite();
  const glm::dvec3 c = s.viewing.window.centre;
  if (view == View::OnAxis)
    s.viewing.eye = c + glm::dvec3(0.0, 0.0, 2.5); // above the table centre
  else if (view == View::Grazing)
    s.viewing.eye = c + glm::dvec3(0.25, -3.8, 0.45); // low, along the table, ~7 degrees up
  // Oblique: the default gallery eye.
  s.keystone = mode;
  return s;
}

// n user planes per mesh item, in the object's frame, around the centre of its bounds:
// normals on a spiral, each plane a quarter of the radius from the centre, so that the
// kept part is a polytope cut out of the object.
void addPlanes(scene::FrameSpec& f, int n) {
  for (scene::FrameItem& it : f.items) {
    if (it.background || n == 0)
      continue;
    glm::dvec3 lo(1e30), hi(-1e30);
    for (const glm::vec3& p : it.mesh->positions) {
      lo = glm::min(lo, glm::dvec3(p));
      hi = glm::max(hi, glm::dvec3(p));
    }
    const glm::dvec3 c = 0.5 * (lo + hi);
    const double r = 0.5 * glm::length(hi - lo);
    for (int k = 0; k < n && it.planes.size() < raster::kMaxClipPlanes; ++k) {
      const double z = 1.0 - (2.0 * k + 1.0) / n * 0.9, a = 2.399963 * k; // golden angle
      const glm::dvec3 nrm(std::sqrt(1 - z * z) * std::cos(a), std::sqrt(1 - z * z) * std::sin(a), z);
      it.planes.emplace_back(nrm, -glm::dot(nrm, c) + 0.25 * r);
    }
  }
}

// Renders with ours and both oracles and checks every rule, reporting the counts.
void checkFrame(const scene::FrameSpec& f, const std::string& label) {
  const Coverage cov = classify(f);
  const Image ours = renderOurs(f);
  const Image oracles[2] = {renderEmbree(f), renderGl(f)};
  for (int k = 0; k < 2; ++k) {
    const Comparison c = compare(f, cov, ours, oracles[k], k == 0 ? 1 : 2);
    INFO(label << " vs " << c.oracle << ": FULL " << c.full << " NONE " << c.none << " PARTIAL "
               << c.partial << "; FULL/NONE mismatches " << c.fullMismatches << "/"
               << c.noneMismatches << "; depth over bound " << c.depthOverBound << " (max "
               << c.maxDepthError << ", bound " << c.boundAtMax << "); colour >1 " << c.colorOver1
               << "/" << c.colorCompared << " >2 " << c.colorOver2 << "; textured >8 "
               << c.texturedOver8 << "/" << c.texturedCompared);
    CHECK(c.fullMismatches == 0);
    CHECK(c.noneMismatches == 0);
    CHECK(c.depthOk());
    CHECK(c.colorOk());
    CHECK(c.texturedOk());
    // Something is drawn and compared: a frame of background alone proves nothing.
    CHECK(c.full > 1000);
  }
}

fs::path cachedMesh(const char* file) {
  return fs::path(RTB_SOURCE_DIR) / ".cache" / "meshes" / file;
}

// The matrix for one scene: three eyes, three keystone modes, 0/1/2/6 added planes.
void runMatrix(const scene::Scene& sc, const std::string& sceneName) {
  constexpr int kWidth = 512, kHeight = 384;
  const scene::FrameSpec base =
      scene::describeFrame(sc, siteFor(View::Oblique, projection::KeystoneMode::Exact), kWidth, kHeight);
  for (View view : {View::OnAxis, View::Oblique, View::Grazing})
    for (projection::KeystoneMode mode : {projection::KeystoneMode::None,
                                          projection::KeystoneMode::Paper,
                                          projection::KeystoneMode::Exact})
      for (int planes : {0, 1, 2, 6}) {
        scene::FrameSpec f = scene::withSite(base, siteFor(view, mode));
        addPlanes(f, planes);
        checkFrame(f, fmt::format("{}, {} eye, keystone {}, +{} planes", sceneName, name(view),
                                  projection::toString(mode), planes));
      }
}

scene::Scene wholePhantom() {
  scene::Scene sc = scene::defaultScene();
  for (scene::SceneMesh& m : sc.meshes)
    m.peel = 0.0;
  return sc;
}

} // namespace

TEST_CASE("cross-check matrix: the whole phantom", "[reference][matrix]") {
  runMatrix(wholePhantom(), "phantom");
}

TEST_CASE("cross-check matrix: the peeled phantom (the default scene)", "[reference][matrix]") {
  runMatrix(scene::defaultScene(), "peeled phantom");
}

TEST_CASE("cross-check matrix: real meshes from libcgal-demo", "[reference][matrix]") {
  for (const char* file : {"bunny00.off", "head.off", "femur.off"}) {
    const fs::path p = cachedMesh(file);
    REQUIRE(fs::exists(p)); // scripts/fetch-meshes.sh (run by test.sh) puts them there
    runMatrix(scene::meshScene(p.string()), file);
  }
}
