// The CT scan of the mummy, its NRRD files, the surfaces made from it, the three
// photographs and the textured phantom.
#include <cmath>
#include <cstring>
#include <map>

#include <catch2/catch.hpp>
#include <embree3/rtcore.h>

#include <projection/errors.h>
#include <raster/draw.h>
#include <raster/pipeline.h>
#include <raster/resolve.h>
#include <scene/phantom.h>
#include <scene/photographs.h>
#include <scene/surfaces.h>
#include <scene/volume.h>

#include "test_util.h"

using namespace scene;
using testutil::closedAndOriented;

namespace {

const Volume& scan() {
  static const Volume v = makeScan();
  return v;
}

uint8_t labelAt(const Volume& v, glm::dvec3 body, int16_t* hu = nullptr) {
  const glm::dvec4 idx = glm::inverse(v.bodyFromIndex) * glm::dvec4(body, 1.0);
  const int i = int(std::lround(idx.x)), j = int(std::lround(idx.y)), k = int(std::lround(idx.z));
  REQUIRE(i >= 0);
  REQUIRE(j >= 0);
  REQUIRE(k >= 0);
  REQUIRE(i < v.dims.x);
  REQUIRE(j < v.dims.y);
  REQUIRE(k < v.dims.z);
  if (hu)
    *hu = v.hu[v.index(i, j, k)];
  return v.labels[v.index(i, j, k)];
}

uint8_t label(PhantomObject o) {
  return uint8_t(int(o) + 1);
}

// Embree, for what our rasteriser did not make: the silhouettes of the photographs and
// the linen's self-intersection.
struct EmbreeMesh {
  RTCDevice device = rtcNewDevice(nullptr);
  RTCScene scene = rtcNewScene(device);
  explicit EmbreeMesh(const Mesh& m) {
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, m.positions.size()));
    std::memcpy(v, m.positions.data(), m.positions.size() * 12);
    auto* i = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, m.triangles()));
    std::memcpy(i, m.indices.data(), m.indices.size() * 4);
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(scene);
  }
  ~EmbreeMesh() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
};

struct EdgeContext {
  RTCIntersectContext ctx;
  const Mesh* mesh;
  uint32_t a, b; // the edge's vertices: triangles that share one are not crossings
};

// Whether the segment from p to q meets the triangle (A, B, C), its ends and edges included, in
// double precision (Moeller and Trumbore's test, without a tolerance).
bool segmentMeetsTriangle(glm::dvec3 p, glm::dvec3 q, glm::dvec3 A, glm::dvec3 B, glm::dvec3 C) {
  const glm::dvec3 d = q - p, e1 = B - A, e2 = C - A, s = glm::cross(d, e2);
  const double det = glm::dot(e1, s);
  if (det == 0.0)
    return false; // parallel to the triangle's plane
  const glm::dvec3 o = p - A, r = glm::cross(o, e1);
  const double u = glm::dot(o, s) / det, v = glm::dot(d, r) / det, t = glm::dot(e2, r) / det;
  return u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t >= 0.0 && t <= 1.0;
}

// Embree's hits are candidates: a triangle that shares a vertex with the edge is not a crossing,
// and a hit the exact test above does not confirm is none either. (Embree's single-precision
// test reported one, at t = 0, on a ray that starts in a triangle's plane outside it.)
void keepConfirmedCrossings(const RTCFilterFunctionNArguments* args) {
  const auto* c = reinterpret_cast<const EdgeContext*>(args->context);
  const uint32_t prim = RTCHitN_primID(args->hit, args->N, 0);
  const uint32_t* t = &c->mesh->indices[3 * size_t(prim)];
  for (int k = 0; k < 3; ++k)
    if (t[k] == c->a || t[k] == c->b)
      args->valid[0] = 0;
  const std::vector<glm::vec3>& at = c->mesh->positions;
  if (args->valid[0] != 0 &&
      !segmentMeetsTriangle(at[c->a], at[c->b], at[t[0]], at[t[1]], at[t[2]]))
    args->valid[0] = 0;
}

// Edges of the mesh that cross one of its triangles (not one of their own).
size_t selfCrossings(const Mesh& m) {
  EmbreeMesh e(m);
  size_t crossings = 0;
  for (size_t t = 0; t < m.indices.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = m.indices[t + k], b = m.indices[t + (k + 1) % 3];
      if (a > b)
        continue; // each edge once
      EdgeContext c;
      rtcInitIntersectContext(&c.ctx);
      c.ctx.filter = keepConfirmedCrossings;
      c.mesh = &m, c.a = a, c.b = b;
      const glm::vec3 d = m.positions[b] - m.positions[a];
      RTCRay r{};
      r.org_x = m.positions[a].x, r.org_y = m.positions[a].y, r.org_z = m.positions[a].z;
      r.dir_x = d.x, r.dir_y = d.y, r.dir_z = d.z;
      r.tnear = 0.0f, r.tfar = 1.0f, r.mask = 0xFFFFFFFFu;
      rtcOccluded1(e.scene, &c.ctx, &r);
      if (r.tfar < 0.0f)
        ++crossings;
    }
  return crossings;
}

} // namespace

TEST_CASE("the scan: labels and densities where the anatomy says", "[scene][scan]") {
  const Volume& v = scan();
  REQUIRE(v.dims == glm::ivec3(128, 128, 488));
  int16_t hu = 0;
  // Inside the cranium, the femurs' shafts, a vertebral body: bone.
  for (glm::dvec3 p :
       {glm::dvec3(0, 0.43, 0.09), glm::dvec3(0.06, -0.20, 0.052), glm::dvec3(-0.06, -0.20, 0.052),
        glm::dvec3(0, 0.335 - 13 * 0.405 / 23, 0.046)}) {
    const uint8_t l = labelAt(v, p, &hu);
    INFO(p.x << " " << p.y << " " << p.z << ": label " << int(l));
    REQUIRE(l >= 1);
    REQUIRE(l <= 7);
    REQUIRE(hu > 300);
  }
  REQUIRE(labelAt(v, {0, 0.43, 0.09}) == label(PhantomObject::Skull));
  REQUIRE(labelAt(v, {0.06, -0.20, 0.052}) == label(PhantomObject::LegUpper));
  REQUIRE(labelAt(v, {0, 0.335 - 13 * 0.405 / 23, 0.046}) == label(PhantomObject::Spine)); // T6
  REQUIRE(labelAt(v, {-0.03, 0.05, 0.07}, &hu) == label(PhantomObject::Liver));
  REQUIRE(std::abs(hu - 95) < 40);
  REQUIRE(labelAt(v, {0.012, 0.165, 0.085}) == label(PhantomObject::Heart));
  // The orbits are open: the eye socket is not bone.
  REQUIRE(labelAt(v, {0.024, 0.426, 0.160}) != label(PhantomObject::Skull));
  // Outside the linen, air; just over the chest, linen; the lungs mostly air.
  REQUIRE(labelAt(v, {0.21, 0.0, 0.10}, &hu) == kLabelAir);
  REQUIRE(hu < -990);
  REQUIRE(labelAt(v, {0.0, 0.15, 0.148}) == label(PhantomObject::Linen));
  REQUIRE(labelAt(v, {0.05, 0.17, 0.06}, &hu) == kLabelTissue);
  REQUIRE(hu < -600);
  // Every Table 1 object has voxels, and none reaches the border.
  REQUIRE_NOTHROW(checkVolume(v, "scan"));
}

TEST_CASE("the scan's labels round-trip through Teem's NRRD", "[scene][scan]") {
  testutil::Scratch s;
  const Volume& v = scan();
  writeLabels(v, s.dir / "labels.seg.nrrd");
  writeDensities(v, s.dir / "volume.nrrd");
  const Volume back = readLabelVolume((s.dir / "labels.seg.nrrd").string());
  REQUIRE(back.dims == v.dims);
  REQUIRE(back.labels == v.labels);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      REQUIRE(std::abs(back.bodyFromIndex[c][r] - v.bodyFromIndex[c][r]) < 1e-12);
  REQUIRE(back.segments.size() == v.segments.size());
  for (size_t i = 0; i < v.segments.size(); ++i) {
    REQUIRE(back.segments[i].name == v.segments[i].name);
    REQUIRE(back.segments[i].label == v.segments[i].label);
  }
  // The densities' file is not a labelled volume: it names no labels.
  REQUIRE_THROWS_WITH(readLabelVolume((s.dir / "volume.nrrd").string()),
                      Catch::Contains("volume.nrrd") && Catch::Contains("no labels are named"));
}

TEST_CASE("bad labelled volumes are one input error each", "[scene][scan]") {
  testutil::Scratch s;
  // A small volume: a box of linen round a box of skin round every object's voxel.
  Volume v;
  v.dims = {16, 16, 20};
  v.bodyFromIndex = glm::dmat4(0.01);
  v.bodyFromIndex[3][3] = 1.0;
  v.labels.assign(v.voxels(), kLabelAir);
  for (const PhantomObjectInfo& o : phantomObjects())
    v.segments.push_back({std::string(o.name), label(o.object), glm::vec3(1)});
  for (int k = 2; k < 18; ++k)
    for (int j = 2; j < 14; ++j)
      for (int i = 2; i < 14; ++i)
        v.labels[v.index(i, j, k)] = label(PhantomObject::Linen);
  for (int k = 4; k < 16; ++k)
    for (int j = 4; j < 12; ++j)
      for (int i = 4; i < 12; ++i)
        v.labels[v.index(i, j, k)] = label(PhantomObject::Skin);
  for (int o = 0; o < 9; ++o)
    v.labels[v.index(6 + o % 3, 6 + (o / 3) % 3, 6 + o)] = uint8_t(o + 1);
  const std::string good = (s.dir / "good.seg.nrrd").string();
  writeLabels(v, good);
  REQUIRE_NOTHROW(checkVolume(readLabelVolume(good), good));

  auto refused = [&](const std::string& path, const std::string& what) {
    INFO(path);
    bool threw = false;
    try {
      checkVolume(readLabelVolume(path), path);
    } catch (const projection::InputError& e) {
      threw = true;
      const std::string m = e.what();
      INFO(m);
      REQUIRE(m.find(path) != std::string::npos);
      REQUIRE(m.find(what) != std::string::npos);
      REQUIRE(m.find('\n') == std::string::npos);
    }
    REQUIRE(threw);
  };
  refused(s.write("text.nrrd", "x y z\n1 2 3\n"), "not a NRRD file");
  refused(s.write("header.nrrd", "NRRD0004\ntype: short\ndimension: three\n\n"), "header");
  refused(
      s.write("twod.nrrd", "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 4 4\nencoding: raw\n\n" +
                               std::string(16, '\0')),
      "3 dimensions");
  refused(s.write("float.nrrd",
                  "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: "
                  "raw\n\n" +
                      std::string(32, '\0')),
          "integers");
  refused(s.write("huge.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 100000 100000 "
                               "100000\nencoding: raw\n\n"),
          "voxels");
  refused(s.write("short.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: "
                                "raw\nSegment0_Name:=skull\nSegment0_LabelValue:=1\n\nab"),
          "data");
  // Teem looks for ":=" only before a line's first ": ", and names the line's key in its
  // message when that fails, through a fixed buffer (a long one overflowed its stack
  // under the fuzzer): such a line is refused before Teem reads it.
  refused(s.write("key.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n" +
                                  std::string(1500, 'k') + ": v:=w\nencoding: raw\n\n" +
                                  std::string(8, '\1')),
          "key/value");
  // Gzip data that does not decode is refused before Teem reads it (Teem leaks its zlib state on
  // such a stream): one corrupted in the middle, one cut short.
  {
    const std::string file = testutil::slurp(good);
    const size_t data = file.find("\n\n") + 2;
    std::string corrupt = file;
    for (size_t i = data + 20; i < data + 40 && i < corrupt.size(); ++i)
      corrupt[i] = static_cast<char>(corrupt[i] ^ 0x5A);
    refused(s.write("corrupt.seg.nrrd", corrupt), "the gzip data does not decode");
    refused(s.write("cut.seg.nrrd", file.substr(0, data + (file.size() - data) / 2)),
            "the gzip data does not decode");
  }
  refused(s.write("detached.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n"
                                   "encoding: raw\ndata file: /etc/hostname\n\n"),
          "detached");
  {
    Volume w = v;
    w.segments.erase(w.segments.begin() + 7); // liver unnamed
    writeLabels(w, s.dir / "unnamed.seg.nrrd");
    refused((s.dir / "unnamed.seg.nrrd").string(), "no label is named \"liver\"");
  }
  {
    Volume w = v;
    for (uint8_t& l : w.labels)
      if (l == label(PhantomObject::Heart))
        l = label(PhantomObject::Skin);
    writeLabels(w, s.dir / "empty.seg.nrrd");
    refused((s.dir / "empty.seg.nrrd").string(), "has no voxels");
  }
  {
    Volume w = v;
    w.labels[w.index(0, 8, 10)] = label(PhantomObject::Linen);
    writeLabels(w, s.dir / "border.seg.nrrd");
    refused((s.dir / "border.seg.nrrd").string(), "reaches the border");
  }
  // The command line builds from a good one (not writing the scan) ...
  const testutil::Run ok = testutil::rtb("phantom --triangles 2000 --volume \"" + good +
                                         "\" --out \"" + (s.dir / "built").string() + "\"");
  INFO(ok.err);
  REQUIRE(ok.exitCode == 0);
  for (const char* f : {"skull.off", "linen.off", "photographs.png", "photograph_left.png",
                        "cameras.toml", "phantom.json"})
    REQUIRE(std::filesystem::exists(s.dir / "built" / f));
  REQUIRE(!std::filesystem::exists(s.dir / "built" / "volume.nrrd"));
  REQUIRE(loadMesh((s.dir / "built" / "linen.off").string()).triangles() > 0);
  // ... and refuses a bad one: exit 2, one line, nothing written.
  const testutil::Run r =
      testutil::rtb("phantom --volume \"" + (s.dir / "border.seg.nrrd").string() + "\" --out \"" +
                    (s.dir / "out").string() + "\"");
  REQUIRE(r.exitCode == 2);
  REQUIRE(r.err.find("reaches the border") != std::string::npos);
  REQUIRE(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  REQUIRE(!std::filesystem::exists(s.dir / "out"));
}

TEST_CASE("the phantom builds from scratch as it is cached, from surfaces well above Table 1",
          "[scene][scan]") {
#ifdef RTB_SANITIZED
  // Under ASan, OpenMesh's decimation of the full scan takes many minutes: the same
  // build, every stage of it, on a scan a third as fine, without the comparisons that
  // need the full one (the release build's run of this test makes them).
  ScanParameters coarse;
  coarse.dims = {44, 44, 164};
  const Volume small = makeScan(coarse);
  REQUIRE_NOTHROW(checkVolume(small, "coarse scan"));
  const Phantom fresh = buildPhantom(small, 20000);
  for (const PhantomObjectInfo& info : phantomObjects()) {
    INFO(info.name);
    REQUIRE(closedAndOriented(fresh[info.object]));
  }
  // Its thin bones break into many small pieces, each kept at 4 triangles or more: the
  // single-piece outer layers still meet their shares.
  for (PhantomObject o : {PhantomObject::Skin, PhantomObject::Linen}) {
    const double share = 20000.0 * phantomObjects()[size_t(o)].paperTriangles / kPaperTriangles;
    REQUIRE(double(fresh[o].triangles()) <= share * 1.01 + 1);
    REQUIRE(double(fresh[o].triangles()) >= share * 0.5);
  }
  REQUIRE(selfCrossings(fresh[PhantomObject::Linen]) == 0);
#else
  PhantomReport report;
  const Phantom fresh = buildPhantom(scan(), kPaperTriangles, &report);
  (void)makePhantom(kPaperTriangles); // built and written, if the cache did not have it yet
  PhantomReport read;
  const Phantom cached = makePhantom(kPaperTriangles, &read);
  REQUIRE(read.fromCache); // read back from the cache, not a second build
  for (const PhantomObjectInfo& info : phantomObjects()) {
    const size_t o = size_t(info.object);
    INFO(info.name << ": surface of " << report.fullTriangles[o] << " triangles");
    REQUIRE(report.fullTriangles[o] >= 2 * info.paperTriangles);
    REQUIRE(fresh.meshes[o].positions == cached.meshes[o].positions);
    REQUIRE(fresh.meshes[o].indices == cached.meshes[o].indices);
    // Normals are not cached: a cached phantom's are computed again from the drawn order, and a
    // fresh one's must be the same bit for bit, or its pictures differ from the cache's.
    REQUIRE(fresh.meshes[o].normals == cached.meshes[o].normals);
  }
  REQUIRE(fresh.linenTextured.mesh.normals == cached.linenTextured.mesh.normals);
  REQUIRE(fresh.photographs == cached.photographs);
  REQUIRE(fresh.silhouetteSamples == cached.silhouetteSamples);
  REQUIRE(fresh.linenTextured.uvs == cached.linenTextured.uvs);
  // The linen does not pass through itself.
  REQUIRE(selfCrossings(fresh[PhantomObject::Linen]) == 0);
#endif
}

TEST_CASE("the linen crossing itself is found", "[scene][scan]") {
  // Two tetrahedra through each other: the test above can fail.
  Mesh m = icosphere(1);
  const size_t n = m.positions.size();
  Mesh other = icosphere(1);
  for (glm::vec3& p : other.positions)
    m.positions.push_back(p + glm::vec3(0.5f, 0.0f, 0.0f));
  for (uint32_t i : other.indices)
    m.indices.push_back(i + uint32_t(n));
  REQUIRE(selfCrossings(icosphere(2)) == 0);
  REQUIRE(selfCrossings(m) > 0);
}

TEST_CASE("each photograph's silhouette is the full outer layer's seen from its focal point",
          "[scene][scan]") {
  const Mesh outer = isoSurface(scan(), PhantomObject::Linen);
  REQUIRE(closedAndOriented(outer));
  const std::vector<uint32_t> composite = takePhotographs(outer, photoCameras(), 0); // no gutter
  const uint32_t backdrop =
      raster::packRgba8(kPhotoBackground.r, kPhotoBackground.g, kPhotoBackground.b, 255);
  EmbreeMesh e(outer);
  for (const PhotoCamera& cam : photoCameras()) {
    // Embree's rays through the pixel centres, from the camera's own parameters.
    const glm::dvec3 fwd = glm::normalize(cam.direction);
    const glm::dvec3 right = glm::normalize(glm::cross(fwd, cam.up)), up = glm::cross(right, fwd);
    const double ty = std::tan(glm::radians(cam.fovYDeg) / 2), tx = ty * cam.rect.z / cam.rect.w;
    size_t both = 0, either = 0;
    for (int y = 0; y < cam.rect.w; ++y) // y from the picture's top
      for (int x = 0; x < cam.rect.z; ++x) {
        const glm::dvec3 d = fwd + ((x + 0.5) / cam.rect.z * 2 - 1) * tx * right +
                             (1 - (y + 0.5) / cam.rect.w * 2) * ty * up;
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRay r{};
        r.org_x = float(cam.focal.x), r.org_y = float(cam.focal.y), r.org_z = float(cam.focal.z);
        r.dir_x = float(d.x), r.dir_y = float(d.y), r.dir_z = float(d.z);
        r.tnear = 0.0f, r.tfar = 1e30f, r.mask = 0xFFFFFFFFu;
        rtcOccluded1(e.scene, &ctx, &r);
        const bool ray = r.tfar < 0.0f;
        const int row = kCompositeSize - 1 - (cam.rect.y + y);
        const bool photo = composite[size_t(row) * kCompositeSize + cam.rect.x + x] != backdrop;
        both += ray && photo;
        either += ray || photo;
      }
    const double iou = double(both) / double(either);
    WARN(cam.name << " photograph against Embree's silhouette: IoU " << iou << " over " << either
                  << " pixels");
    REQUIRE(either > 50000);
    REQUIRE(iou >= 0.99);
  }
}

TEST_CASE("the textured Table 1 phantom reproduces the frontal photograph", "[scene][scan]") {
  const Phantom& ph = makePhantom();
  const PhotoCamera& cam = photoCameras()[0];
  const raster::Texture tex =
      raster::Texture::fromRgba8(kCompositeSize, kCompositeSize, ph.photographs, true);
  raster::Framebuffer fb(cam.rect.z, cam.rect.w);
  raster::DrawCall d;
  d.positions = ph.linenTextured.mesh.positions;
  d.indices = ph.linenTextured.mesh.indices;
  d.uvs = ph.linenTextured.uvs;
  d.clipFromObject = cam.clipFromBody();
  d.state.shading = raster::Shading::Textured;
  d.state.texture = &tex;
  d.state.cullBackFaces = true;
  raster::Rasterizer().draw(fb, {&d, 1}, raster::ClearValues{});
  const std::vector<uint8_t> rgba = raster::resolveColor(fb); // bottom-up
  const std::vector<uint32_t> prim = raster::resolvePrimitive(fb);
  const uint32_t backdrop =
      raster::packRgba8(kPhotoBackground.r, kPhotoBackground.g, kPhotoBackground.b, 255);
  // Over both silhouettes, and over the pixels whose triangle takes the frontal view (the
  // others sample a lateral photograph, lit from its own camera).
  double se[2] = {0, 0};
  size_t n[2] = {0, 0};
  for (int y = 0; y < cam.rect.w; ++y)
    for (int x = 0; x < cam.rect.z; ++x) {
      const int row = kCompositeSize - 1 - (cam.rect.y + (cam.rect.w - 1 - y));
      const uint32_t photo = ph.photographs[size_t(row) * kCompositeSize + cam.rect.x + x];
      const size_t at = size_t(y) * cam.rect.z + x;
      if (photo == backdrop || prim[at] == raster::kNoPrimitive)
        continue;
      const bool frontal = ph.linenTextured.view[prim[at]] == 0;
      for (int c = 0; c < 3; ++c) {
        const double e = double(rgba[4 * at + c]) - double((photo >> (8 * c)) & 0xFF);
        se[0] += e * e;
        se[1] += frontal ? e * e : 0.0;
      }
      ++n[0];
      n[1] += frontal;
    }
  const double psnr = 10.0 * std::log10(255.0 * 255.0 / (se[0] / (3.0 * n[0])));
  const double psnrFrontal = 10.0 * std::log10(255.0 * 255.0 / (se[1] / (3.0 * n[1])));
  WARN("textured Table 1 phantom against the frontal photograph: PSNR "
       << psnr << " dB over " << n[0] << " pixels, " << psnrFrontal << " dB over the " << n[1]
       << " of triangles that take the frontal view");
  REQUIRE(n[0] > 100000);
  REQUIRE(n[1] > n[0] / 2);
  REQUIRE(psnr >= 24.0);
  REQUIRE(psnrFrontal >= 60.0);
}

TEST_CASE("Loop subdivision and decimation keep a mesh closed", "[scene][scan]") {
  const Mesh s = subdivide(icosphere(2), 2);
  REQUIRE(s.triangles() == 320u * 16);
  REQUIRE(closedAndOriented(s));
  const Mesh d = decimate(s, 1000);
  REQUIRE(d.triangles() <= 1000);
  REQUIRE(d.triangles() >= 990);
  REQUIRE(closedAndOriented(d));
  for (const glm::vec3& p : d.positions) // still the unit sphere, nearly
    REQUIRE(std::abs(glm::length(p) - 1.0f) < 0.03f);
}
