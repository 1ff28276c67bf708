// Adaptive detail (scene/lod.h, scene/calibration.h, rtb lod's measurements): the
// progressive chain against OpenMesh's own collapses, the levels' texture coordinates,
// image quality of carried against re-projected coordinates, the backdrop texels, the
// level chosen for a frame rate, and the cameras recovered by calibration.
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <algorithm>
#include <bit>
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>
#include <rtb/lod.h>
#include <rtb/render.h>

#include <projection/errors.h>
#include <projection/site.h>
#include <raster/draw.h>
#include <scene/calibration.h>
#include <scene/frame.h>
#include <scene/lod.h>
#include <scene/phantom.h>
#include <scene/photographs.h>
#include <scene/scene_file.h>

#include "test_util.h"

using namespace scene;
using testutil::closedAndOriented;

namespace {

const Phantom& phantom() {
  static const Phantom ph = makePhantom();
  return ph;
}

uint32_t backdrop() {
  return raster::packRgba8(kPhotoBackground.r, kPhotoBackground.g, kPhotoBackground.b, 255);
}

} // namespace

TEST_CASE("every level of the linen's chain is closed, manifold and oriented, at the count asked "
          "for",
          "[scene][lod]") {
  const Phantom& ph = phantom();
  const Mesh& linen = ph[PhantomObject::Linen];
  const ProgressiveChain& chain = ph.linenChain;
  REQUIRE(chain.triangles == linen.triangles());
  REQUIRE(chain.smallest() <= uint64_t(std::ceil(kSmallestLevel * double(linen.triangles()))));
  const std::vector<uint64_t> ladder = lodLadder(linen.triangles());
  REQUIRE(ladder.front() == linen.triangles());
  REQUIRE(ladder.back() == uint64_t(std::ceil(kSmallestLevel * double(linen.triangles()))));
  for (uint64_t n : ladder) {
    const LodMesh lm = meshAtLevel(linen, chain, n);
    INFO(n);
    CHECK(lm.mesh.triangles() <= n);
    CHECK(lm.mesh.triangles() + 1 >= n);
    CHECK(closedAndOriented(lm.mesh));
    REQUIRE(lm.vertexOf.size() == lm.mesh.positions.size());
    for (size_t v = 0; v < lm.vertexOf.size(); ++v) // collapses keep the positions
      REQUIRE(lm.mesh.positions[v] == linen.positions[lm.vertexOf[v]]);
  }
}

TEST_CASE("a level is what OpenMesh's collapses make, face for face, and each carried corner "
          "keeps its coordinate",
          "[scene][lod]") {
  const Phantom& ph = phantom();
  const Mesh& linen = ph[PhantomObject::Linen];
  const TexturedMesh& full = ph.linenTextured;
  using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;
  OMesh om;
  for (const glm::vec3& p : linen.positions)
    om.add_vertex(OMesh::Point(p.x, p.y, p.z));
  om.request_vertex_status();
  om.request_edge_status();
  om.request_face_status();
  for (size_t t = 0; t < linen.triangles(); ++t) {
    std::vector<OMesh::VertexHandle> f;
    for (int k = 0; k < 3; ++k)
      f.push_back(om.vertex_handle(linen.indices[3 * t + k]));
    const OMesh::FaceHandle fh = om.add_face(f);
    REQUIRE(fh.idx() == int(t));
  }
  const uint64_t target = linen.triangles() / 4;
  const LodMesh lm = meshAtLevel(linen, ph.linenChain, target);
  for (size_t i = 0; i < lm.collapses; ++i) {
    const Collapse c = ph.linenChain.collapses[i];
    const OMesh::HalfedgeHandle h =
        om.find_halfedge(om.vertex_handle(c.from), om.vertex_handle(c.to));
    REQUIRE(h.is_valid());
    REQUIRE(om.is_collapse_ok(h));
    om.collapse(h);
  }
  const TexturedMesh carried = carriedTexture(full, lm);
  size_t faces = 0;
  for (const OMesh::FaceHandle fh : om.faces())
    faces += !om.status(fh).deleted();
  REQUIRE(faces == lm.mesh.triangles());
  // Face by face (OpenMesh's faces keep their index until garbage collection): the same
  // vertices in the same turn; the carried corner the coordinate it had.
  size_t mismatches = 0, uvs = 0;
  for (size_t t = 0; t < lm.faceOf.size(); ++t) {
    const OMesh::FaceHandle fh = om.face_handle(int(lm.faceOf[t]));
    REQUIRE_FALSE(om.status(fh).deleted());
    std::vector<int> ours, theirs;
    for (int k = 0; k < 3; ++k)
      ours.push_back(int(lm.vertexOf[lm.mesh.indices[3 * t + k]]));
    for (const OMesh::VertexHandle v : om.fv_range(fh))
      theirs.push_back(v.idx());
    std::rotate(theirs.begin(), std::find(theirs.begin(), theirs.end(), ours[0]), theirs.end());
    mismatches += ours != theirs;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = carried.mesh.indices[3 * t + k];
      uvs += carried.uvs[v] != full.uvs[full.mesh.indices[3 * lm.faceOf[t] + k]] ||
             carried.mesh.positions[v] != lm.mesh.positions[lm.mesh.indices[3 * t + k]] ||
             carried.view[t] != full.view[lm.faceOf[t]];
    }
  }
  CHECK(mismatches == 0);
  CHECK(uvs == 0);
  // And carrying moved coordinates: many corners now sit on another vertex.
  size_t moved = 0;
  for (size_t t = 0; t < lm.faceOf.size(); ++t)
    for (int k = 0; k < 3; ++k)
      moved += lm.vertexOf[lm.mesh.indices[3 * t + k]] != linen.indices[3 * lm.faceOf[t] + k];
  CHECK(moved > lm.faceOf.size() / 4);
}

TEST_CASE("every re-projected triangle's coordinates lie in its own view's picture, on the object",
          "[scene][lod]") {
  const Phantom& ph = phantom();
  const Mesh& linen = ph[PhantomObject::Linen];
  for (uint64_t n : lodLadder(linen.triangles())) {
    const TexturedMesh tm =
        reprojectedTexture(meshAtLevel(linen, ph.linenChain, n), photoCameras());
    REQUIRE(tm.view.size() == tm.mesh.triangles());
    size_t outside = 0, onBackdrop = 0;
    for (size_t t = 0; t < tm.view.size(); ++t) {
      const glm::ivec4 r = photoCameras()[tm.view[t]].rect;
      for (int k = 0; k < 3; ++k) {
        const glm::vec2 uv = tm.uvs[tm.mesh.indices[3 * t + k]];
        const int s = int(std::floor(uv.x * kCompositeSize));
        const int row = int(std::floor(uv.y * kCompositeSize)); // bottom-up
        const int top = kCompositeSize - 1 - row;
        outside += s < r.x || s >= r.x + r.z || top < r.y || top >= r.y + r.w;
        onBackdrop += ph.photographs[size_t(row) * kCompositeSize + s] == backdrop();
      }
    }
    INFO(n << " triangles");
    // A level's vertices are vertices of the photographed surface: each lands inside its
    // silhouette (or its gutter), whatever the level.
    CHECK(outside == 0);
    CHECK(onBackdrop == 0);
  }
}

TEST_CASE("re-projected is ahead of carried at every level at or below 50 %, and backdrop "
          "texels appear only at extreme decimation",
          "[scene][lod]") {
  const scene::FrameSpec frame = rtb::describeInputs(rtb::FrameRequest{});
  const Phantom& ph = *frame.instance->phantom;
  const Mesh& linen = ph[PhantomObject::Linen];
  std::vector<rtb::StudyEye> eyes = rtb::studyEyes(frame.site.site);
  REQUIRE(eyes.size() == 3);
#ifdef RTB_SANITIZED
  eyes.resize(1); // one eye: the sanitizer's build draws ten times slower
#endif
  constexpr int w = 384, h = 1024; // the window's proportions, as rtb lod draws it
  for (const rtb::StudyEye& e : eyes) {
    const reference::Image full =
        reference::renderOurs(rtb::outerLayerView(frame, e.eye, w, h, ph.linenTextured));
    const rtb::LevelQuality same =
        rtb::measureLevel(frame, e.eye, w, h, full, ph.linenTextured, ph.linenTextured);
    INFO(e.name);
    CHECK(std::isinf(same.psnrReprojected));
    CHECK(same.ssimReprojected == Approx(1.0));
    CHECK(same.backgroundReprojected == 0.0);
    double extreme = 0.0;
    for (double f : {0.5, 0.2, 0.05, kSmallestLevel}) {
      const uint64_t n = uint64_t(std::ceil(f * double(linen.triangles())));
      const LodMesh lm = meshAtLevel(linen, ph.linenChain, n);
      const rtb::LevelQuality q =
          rtb::measureLevel(frame, e.eye, w, h, full, carriedTexture(ph.linenTextured, lm),
                            reprojectedTexture(lm, photoCameras()));
      INFO(n << " triangles: PSNR carried " << q.psnrCarried << ", re-projected "
             << q.psnrReprojected << "; SSIM " << q.ssimCarried << ", " << q.ssimReprojected
             << "; backdrop " << q.backgroundReprojected);
      CHECK(q.psnrReprojected > q.psnrCarried);
      CHECK(q.ssimReprojected > q.ssimCarried);
      CHECK(q.backgroundCarried == 0.0); // carried coordinates never leave the silhouettes
      if (f >= 0.05)
        CHECK(q.backgroundReprojected == 0.0);
      extreme = q.backgroundReprojected;
    }
    CHECK(extreme > 0.0); // the paper's failure: the silhouette exceeds the photograph's
  }
}

TEST_CASE("the level chosen for a frame rate meets it where one can, the largest that does, and "
          "never grows with the target",
          "[scene][lod]") {
  scene::FrameSpec frame = rtb::describeInputs(rtb::FrameRequest{});
  const LodChoice measured = adaptOuterLayer(frame, 23.0, {}, 1);
  REQUIRE(measured.levels.size() == lodLadder(39544).size());
  CHECK(outerLayerTriangles(frame) == measured.levels[measured.chosen].triangles);
  uint64_t last = UINT64_MAX;
  for (double fps = 1.0; fps <= 1000.0; fps *= 1.25) {
    const LodChoice c = chooseLod(measured.levels, fps);
    const uint64_t n = c.levels[c.chosen].triangles;
    INFO(fps << " Hz: " << n);
    CHECK(n <= last);
    last = n;
    if (c.met) {
      CHECK(c.levels[c.chosen].ms <= c.budgetMs);
      for (const LodTiming& l : c.levels) // none larger meets it
        if (l.triangles > n)
          CHECK(l.ms > c.budgetMs);
    } else {
      CHECK(n == c.levels.back().triangles);
      for (const LodTiming& l : c.levels)
        CHECK(l.ms > c.budgetMs);
    }
  }
  CHECK_THROWS_AS(chooseLod(measured.levels, 0.0), std::invalid_argument);
}

TEST_CASE("camera files: written and read back, and one that does not fit the composite refused",
          "[scene][lod]") {
  std::array<PhotoCamera, kPhotoViews> cams = photoCameras();
  cams[1].shift = {1.25, -3.5};
  cams[2].scale = 1.02;
  const auto back = parseCameras(camerasToml(cams), "cameras.toml");
  for (int v = 0; v < kPhotoViews; ++v) {
    CHECK(back[v].name == cams[v].name);
    CHECK(back[v].focal == cams[v].focal);
    CHECK(back[v].direction == cams[v].direction);
    CHECK(back[v].up == cams[v].up);
    CHECK(back[v].fovYDeg == cams[v].fovYDeg);
    CHECK(back[v].rect == cams[v].rect);
    CHECK(back[v].shift == cams[v].shift);
    CHECK(back[v].scale == cams[v].scale);
  }
  std::string bad = camerasToml(photoCameras());
  bad.replace(bad.find("rect = [448"), 11, "rect = [900");
  try {
    parseCameras(bad, "cameras.toml");
    FAIL("accepted a rectangle beyond the composite");
  } catch (const projection::InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("cameras.toml:") && Catch::Contains("view[1].rect") &&
                             Catch::Contains("does not fit"));
  }
}

TEST_CASE("a scene file's lod_triangles and target_fps", "[scene][lod]") {
  const std::string mesh = "\n[[mesh]]\nphantom = \"linen\"\n";
  const Scene a = parseScene("lod_triangles = 8000\n" + mesh, "a.toml");
  CHECK(a.lodTriangles == 8000);
  CHECK(parseScene(writeScene(a), "b.toml").sameContent(a));
  const Scene b = parseScene("target_fps = 60\n" + mesh, "a.toml");
  CHECK(b.targetFps == 60.0);
  CHECK(parseScene(writeScene(b), "b.toml").sameContent(b));
  CHECK_THROWS_WITH(parseScene("target_fps = 0\n" + mesh, "a.toml"),
                    Catch::Contains("a.toml:1: target_fps: must be above 0"));
  CHECK_THROWS_WITH(parseScene("target_fps = 23\nlod_triangles = 800\n" + mesh, "a.toml"),
                    Catch::Contains("target_fps: lod_triangles fixes the count"));
  // A count above the full linen: the line of the key.
  const Scene c = parseScene("\nlod_triangles = 50000\n" + mesh, "c.toml");
  CHECK_THROWS_WITH(
      instantiate(c, projection::computeViewing(projection::defaultSite().viewing)),
      Catch::Contains("c.toml:2: lod_triangles: 50000 is above the full linen's 39544"));
}

#ifndef RTB_SANITIZED // minutes under the sanitizers
TEST_CASE("calibration from perturbed cameras recovers the focal points within 5 mm and the "
          "shifts within 0.5 px",
          "[scene][lod]") {
  const Phantom& ph = phantom();
  const Mesh outer = photographedOuterLayer();
  // What the photographs were taken of, and their silhouettes: the true cameras match.
  for (const PhotoCamera& c : photoCameras()) {
    const std::vector<uint8_t> s = silhouetteOf(outer, c);
    size_t differ = 0;
    for (int y = 0; y < c.rect.w; ++y)
      for (int x = 0; x < c.rect.z; ++x)
        differ += s[size_t(y) * c.rect.z + x] !=
                  ph.silhouettes[size_t(kCompositeSize - c.rect.y - c.rect.w + y) * kCompositeSize +
                                 c.rect.x + x];
    CHECK(differ == 0);
  }
  // The samples: all inside where the pixel centre is inside, at least one there; none
  // where it is outside, but beside the outlines some; partial only beside the outlines.
  size_t partial = 0, contradicting = 0;
  for (size_t k = 0; k < ph.silhouetteSamples.size(); ++k) {
    const int m = std::popcount(ph.silhouetteSamples[k]);
    partial += m > 0 && m < kSilhouetteSamples * kSilhouetteSamples;
    contradicting += ph.silhouettes[k] ? m == 0 : m == kSilhouetteSamples * kSilhouetteSamples;
  }
  CHECK(contradicting == 0);
  CHECK(partial > 5000);  // the three outlines
  CHECK(partial < 20000); // and little else
  const auto start = perturbCameras(photoCameras(), 1);
  const CalibrationReport r = calibrateCameras(outer, ph[PhantomObject::Linen], ph.silhouettes,
                                               ph.silhouetteSamples, start, photoCameras());
  for (const CameraFit& f : r.cameras) {
    WARN(f.name << ": focal point " << f.startFocalErrorMm << " -> " << f.focalErrorMm
                << " mm, shift " << f.startShiftErrorPx << " -> " << f.shiftErrorPx << " px, scale "
                << f.startScaleError << " -> " << f.scaleError << ", vertices in the picture "
                << f.startImageErrorPx << " -> " << f.imageErrorPx << " px RMS, IoU " << f.startIou
                << " -> " << f.iou << " (" << f.evaluations << " silhouettes)");
    CHECK(f.startFocalErrorMm >= 25.0);
    CHECK(f.startShiftErrorPx >= 5.0);
    CHECK(f.focalErrorMm <= 5.0);
    CHECK(f.shiftErrorPx <= 0.5);
    CHECK(f.imageErrorPx <= 0.1);
    CHECK(f.iou >= 0.9999);
  }
}
#endif
