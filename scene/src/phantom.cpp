// The phantom: the Table 1 objects as iso-surfaces of the synthetic CT scan
// (scene/volume.h, scene/surfaces.h), each decimated to its share of the budget; built
// once per budget and kept in a cache (docs/scene.md, "The phantom's cache").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <numbers>
#include <optional>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <raster/framebuffer.h>
#include <scene/calibration.h>
#include <scene/instance.h>
#include <scene/phantom.h>
#include <scene/surfaces.h>

namespace scene {
namespace {

using glm::dvec3;

constexpr Material kBone{"bone", {0.89f, 0.85f, 0.74f, 1.0f}};
constexpr Material kRibs{"bone", {0.84f, 0.80f, 0.68f, 1.0f}};
constexpr Material kDriedSkin{"dried skin", {0.55f, 0.38f, 0.22f, 1.0f}};
constexpr Material kLinen{"linen", {0.95f, 0.92f, 0.84f, 1.0f}, true};
constexpr Material kLiver{"liver", {0.45f, 0.18f, 0.12f, 1.0f}};
constexpr Material kHeart{"heart", {0.62f, 0.14f, 0.13f, 1.0f}};

uint64_t shareOf(const PhantomObjectInfo& info, uint64_t total) {
  const double share = static_cast<double>(info.paperTriangles) / kPaperTriangles;
  return static_cast<uint64_t>(std::llround(share * static_cast<double>(total)));
}

// The cache: one file per budget, checked by a hash of its bytes; anything wrong with
// it (missing, short, another version, a bad hash) and the phantom is built again.
constexpr char kCacheMagic[] = "rtb phantom cache\n";
// What the cache holds besides the scan's version: 2 added the linen's progressive chain, 3 the
// silhouettes at 4 x 4 samples a texel, 4 the meshes' vertices in first-use order, 5 their
// triangles in clusters.
constexpr uint32_t kCacheFormat = 5;

uint64_t fnv1a(const char* p, size_t n) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; ++i)
    h = (h ^ static_cast<unsigned char>(p[i])) * 1099511628211ull;
  return h;
}

std::string cacheName(uint64_t total) {
  const ScanParameters sp;
  return fmt::format("phantom-v{}c{}-{}x{}x{}-{}.bin", kScanVersion, kCacheFormat, sp.dims.x,
                     sp.dims.y, sp.dims.z, total);
}

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void putAll(std::string& out, const std::vector<T>& v) {
  put(out, static_cast<uint64_t>(v.size()));
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

std::string serialise(const Phantom& ph, uint64_t total) {
  std::string out(kCacheMagic);
  put(out, static_cast<uint32_t>(kScanVersion));
  put(out, kCacheFormat);
  put(out, total);
  for (const Mesh& m : ph.meshes) {
    putAll(out, m.positions);
    putAll(out, m.indices);
  }
  putAll(out, ph.linenTextured.mesh.positions);
  putAll(out, ph.linenTextured.mesh.indices);
  putAll(out, ph.linenTextured.uvs);
  putAll(out, ph.linenTextured.view);
  putAll(out, ph.linenTextured.source);
  putAll(out, ph.photographs);
  putAll(out, ph.silhouettes);
  putAll(out, ph.silhouetteSamples);
  putAll(out, ph.linenChain.collapses);
  put(out, fnv1a(out.data(), out.size()));
  return out;
}

std::optional<Phantom> deserialise(const std::string& in, uint64_t total) {
  const size_t magic = sizeof(kCacheMagic) - 1;
  if (in.size() < magic + 12 + 8 || in.compare(0, magic, kCacheMagic) != 0)
    return std::nullopt;
  uint64_t hash;
  std::memcpy(&hash, in.data() + in.size() - 8, 8);
  if (fnv1a(in.data(), in.size() - 8) != hash)
    return std::nullopt;
  size_t at = magic;
  const size_t end = in.size() - 8;
  auto get = [&](auto& v) {
    if (end - at < sizeof(v))
      return false;
    std::memcpy(&v, in.data() + at, sizeof(v));
    at += sizeof(v);
    return true;
  };
  auto getAll = [&](auto& v) {
    uint64_t n;
    if (!get(n) || n > (end - at) / sizeof(v[0]))
      return false;
    v.resize(n);
    std::memcpy(v.data(), in.data() + at, n * sizeof(v[0]));
    at += n * sizeof(v[0]);
    return true;
  };
  uint32_t version, format;
  uint64_t budget;
  if (!get(version) || version != kScanVersion || !get(format) || format != kCacheFormat ||
      !get(budget) || budget != total)
    return std::nullopt;
  Phantom ph;
  ph.budget = total;
  for (Mesh& m : ph.meshes) {
    if (!getAll(m.positions) || !getAll(m.indices) || m.indices.size() % 3 != 0)
      return std::nullopt;
    for (uint32_t i : m.indices)
      if (i >= m.positions.size())
        return std::nullopt;
    computeNormals(m);
  }
  TexturedMesh& tm = ph.linenTextured;
  if (!getAll(tm.mesh.positions) || !getAll(tm.mesh.indices) || !getAll(tm.uvs) ||
      !getAll(tm.view) || !getAll(tm.source) || !getAll(ph.photographs) ||
      !getAll(ph.silhouettes) || !getAll(ph.silhouetteSamples) ||
      !getAll(ph.linenChain.collapses) || at != end)
    return std::nullopt;
  const Mesh& linen = ph[PhantomObject::Linen];
  if (tm.uvs.size() != tm.mesh.positions.size() || tm.source.size() != tm.mesh.positions.size() ||
      tm.view.size() != tm.mesh.triangles() || tm.mesh.indices.size() != linen.indices.size() ||
      ph.photographs.size() != size_t(kCompositeSize) * kCompositeSize ||
      ph.silhouettes.size() != ph.photographs.size() ||
      ph.silhouetteSamples.size() != ph.photographs.size())
    return std::nullopt;
  for (uint32_t i : tm.mesh.indices)
    if (i >= tm.mesh.positions.size())
      return std::nullopt;
  for (uint32_t v : tm.source)
    if (v >= linen.positions.size())
      return std::nullopt;
  ProgressiveChain& chain = ph.linenChain;
  chain.vertices = static_cast<uint32_t>(linen.positions.size());
  chain.triangles = static_cast<uint32_t>(linen.triangles());
  if (2 * chain.collapses.size() >= chain.triangles)
    return std::nullopt;
  for (const Collapse& c : chain.collapses)
    if (c.from >= chain.vertices || c.to >= chain.vertices || c.from == c.to)
      return std::nullopt;
  tm.mesh.normals.clear();
  for (uint32_t v : tm.source)
    tm.mesh.normals.push_back(linen.normals[v]);
  return ph;
}

// An object's surface fine enough to be decimated to `budget`: at least 3 times the budget
// where supersampling (up to 4 times finer) can give it, then Loop subdivision.
Mesh fullSurface(const Volume& scan, const PhantomObjectInfo& info, uint64_t budget,
                 int& supersample, int& subdivisions) {
  int s = 1;
  Mesh full = isoSurface(scan, info.object, s);
  const double want = 3.0 * static_cast<double>(budget);
  if (static_cast<double>(full.triangles()) < want) {
    const int s2 = std::min(
        4, static_cast<int>(std::ceil(std::sqrt(want / static_cast<double>(full.triangles())))));
    if (s2 > s) {
      s = s2;
      full = isoSurface(scan, info.object, s);
    }
  }
  int steps = 0;
  while (static_cast<double>(full.triangles()) * std::pow(4.0, steps) <
         1.2 * static_cast<double>(budget))
    ++steps;
  if (steps > 0)
    full = subdivide(full, steps);
  supersample = s, subdivisions = steps;
  return full;
}

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

} // namespace

const std::array<PhantomObjectInfo, kPhantomObjects>& phantomObjects() {
  static const std::array<PhantomObjectInfo, kPhantomObjects> table = {{
      {PhantomObject::Skull, "skull", 5000, 1, kBone},
      {PhantomObject::Arms, "arms", 9996, 2, kBone},
      {PhantomObject::LegUpper, "leg_upper", 4020, 2, kBone},
      {PhantomObject::Knee, "knee", 1983, 2, kBone},
      {PhantomObject::LegLower, "leg_lower", 5360, 2, kBone},
      {PhantomObject::Chest, "chest", 19964, 1, kRibs},
      {PhantomObject::Spine, "spine", 20000, 1, kBone},
      {PhantomObject::Liver, "liver", 3000, 1, kLiver},
      {PhantomObject::Heart, "heart", 500, 1, kHeart},
      {PhantomObject::Skin, "skin", 14988, 1, kDriedSkin},
      {PhantomObject::Linen, "linen", 39544, 1, kLinen},
  }};
  return table;
}

std::optional<PhantomObject> parsePhantomObject(std::string_view name) {
  for (const PhantomObjectInfo& o : phantomObjects())
    if (o.name == name)
      return o.object;
  return std::nullopt;
}

std::string phantomObjectNames() {
  std::string s;
  for (const PhantomObjectInfo& o : phantomObjects())
    s.append(s.empty() ? "" : ", ").append(o.name);
  return s;
}

uint64_t Phantom::triangles() const {
  uint64_t n = 0;
  for (const Mesh& m : meshes)
    n += m.triangles();
  return n;
}

std::filesystem::path phantomCacheDir() {
  if (const char* dir = std::getenv("RTB_CACHE_DIR"))
    return dir; // empty: no cache
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "rtb";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "rtb";
  return {};
}

Phantom buildPhantom(const Volume& scan, uint64_t totalTriangles, PhantomReport* report) {
  PhantomReport local;
  PhantomReport& r = report ? *report : local;
  Phantom ph;
  ph.budget = totalTriangles;
  std::array<double, kPhantomObjects> surfaceS{}, decimateS{};
  Mesh outer; // the linen at full resolution, for the photographs
  tbb::parallel_for(0, kPhantomObjects, [&](int o) {
    const PhantomObjectInfo& info = phantomObjects()[o];
    const uint64_t budget = shareOf(info, totalTriangles);
    auto t = std::chrono::steady_clock::now();
    Mesh full = fullSurface(scan, info, budget, r.supersample[o], r.subdivisions[o]);
    surfaceS[o] = secondsSince(t);
    r.fullTriangles[o] = full.triangles();
    t = std::chrono::steady_clock::now();
    ph.meshes[o] = decimate(full, budget);
    if (info.object == PhantomObject::Linen)
      outer = std::move(full);
    decimateS[o] = secondsSince(t);
  });
  // Objects whose pieces cannot be made as small as their share (tiny budgets: a closed
  // piece keeps 4 triangles, a ring more) are over it; the others give up the excess, in
  // proportion to what they have, so that the total stays within the budget.
  uint64_t total = 0, give = 0;
  std::array<bool, kPhantomObjects> over{};
  for (int o = 0; o < kPhantomObjects; ++o) {
    const uint64_t share = shareOf(phantomObjects()[o], totalTriangles);
    const uint64_t n = ph.meshes[o].triangles();
    over[o] = n > share + share / 100 + 1;
    total += n;
    give += over[o] ? 0 : n;
  }
  if (total > totalTriangles && give > 2 * (total - totalTriangles)) {
    const uint64_t excess = total - totalTriangles;
    const auto t = std::chrono::steady_clock::now();
    tbb::parallel_for(0, kPhantomObjects, [&](int o) {
      if (over[o])
        return;
      const uint64_t n = ph.meshes[o].triangles();
      ph.meshes[o] = decimate(ph.meshes[o], n - (excess * n + give - 1) / give);
    });
    r.decimateSeconds += secondsSince(t);
  }
  for (int o = 0; o < kPhantomObjects; ++o)
    r.surfaceSeconds += surfaceS[o], r.decimateSeconds += decimateS[o];
  // The order drawn, before anything refers to the triangles or the vertices; each object on its
  // own (the meshlet builder takes about 0.7 s a million triangles). The normals then summed again
  // in that order, as deserialise sums them for a phantom read from the cache: summed in the
  // order before, some differed in their last bits, and a phantom built afresh drew other pixels
  // than the same phantom read back (a million triangles' frame, a fresh build against the cache).
  tbb::parallel_for(0, kPhantomObjects, [&](int o) {
    orderTrianglesInClusters(ph.meshes[o]);
    orderVerticesByFirstUse(ph.meshes[o]);
    computeNormals(ph.meshes[o]);
  });
  // The photographs, of the full-resolution outer layer; its decimated mesh textured.
  const auto t = std::chrono::steady_clock::now();
  ph.photographs = takePhotographs(outer, photoCameras(), kPhotoGutter, &ph.silhouettes);
  ph.silhouetteSamples = silhouetteSamples(outer, photoCameras());
  ph.linenTextured = projectTexture(ph[PhantomObject::Linen], photoCameras());
  r.photographSeconds = secondsSince(t);
  const auto tc = std::chrono::steady_clock::now();
  const Mesh& linen = ph[PhantomObject::Linen];
  ph.linenChain = recordChain(linen, static_cast<uint64_t>(std::ceil(
                                         kSmallestLevel * static_cast<double>(linen.triangles()))));
  r.chainSeconds = secondsSince(tc);
  return ph;
}

Mesh photographedOuterLayer(uint64_t totalTriangles) {
  const PhantomObjectInfo& info = phantomObjects()[static_cast<size_t>(PhantomObject::Linen)];
  int s = 0, steps = 0;
  return fullSurface(makeScan(), info, shareOf(info, totalTriangles), s, steps);
}

Phantom makePhantom(uint64_t totalTriangles, PhantomReport* report) {
  const std::filesystem::path dir = phantomCacheDir();
  const std::filesystem::path file = dir.empty() ? dir : dir / cacheName(totalTriangles);
  if (!file.empty()) {
    std::ifstream in(file, std::ios::binary);
    if (in) {
      std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (std::optional<Phantom> ph = deserialise(bytes, totalTriangles)) {
        if (report)
          report->fromCache = true;
        return std::move(*ph);
      }
    }
  }
  PhantomReport local;
  PhantomReport& r = report ? *report : local;
  const auto t = std::chrono::steady_clock::now();
  const Volume scan = makeScan();
  r.scanSeconds = secondsSince(t);
  Phantom ph = buildPhantom(scan, totalTriangles, &r);
  if (!file.empty()) { // a cache that cannot be written is no cache
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const std::filesystem::path tmp =
        file.string() + fmt::format(".{}.part", static_cast<long>(::getpid()));
    {
      std::ofstream out(tmp, std::ios::binary);
      const std::string bytes = serialise(ph, totalTriangles);
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      if (!out)
        ec = std::make_error_code(std::errc::io_error);
    }
    if (!ec)
      std::filesystem::rename(tmp, file, ec);
    if (ec)
      std::filesystem::remove(tmp, ec);
  }
  return ph;
}

std::vector<uint32_t> wovenTexture(int size) {
  // Plain weave: warp and weft threads alternate over and under every 8 texels; each
  // thread is shaded across its width, with a little deterministic irregularity.
  std::vector<uint32_t> t(static_cast<size_t>(size) * size);
  const int thread = 8;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const int cx = x / thread, cy = y / thread;
      const bool warpOnTop = ((cx + cy) & 1) == 0;
      const double across = warpOnTop ? (x % thread + 0.5) / thread : (y % thread + 0.5) / thread;
      const double shade = 0.78 + 0.22 * std::sin(std::numbers::pi * across);
      const uint32_t h = static_cast<uint32_t>(cx * 73856093u ^ cy * 19349663u);
      const double jitter = 0.96 + 0.04 * ((h >> 7) % 100) / 100.0;
      auto ch = [&](double base) {
        return static_cast<uint32_t>(std::clamp(base * shade * jitter, 0.0, 255.0));
      };
      t[static_cast<size_t>(y) * size + x] = raster::packRgba8(ch(250), ch(244), ch(228), 255);
    }
  return t;
}

std::vector<glm::dvec4> peelPlanes(const Phantom& ph, PhantomObject object,
                                   const PhantomPose& pose) {
  std::vector<glm::dvec4> planes;
  const Bounds e = boundsOf(ph[object]);
  const double f = std::clamp(pose.peel[static_cast<size_t>(object)], 0.0, 1.0);
  if (f > 0.0) // keep y >= cut: peeled from the feet end
    planes.push_back({0.0, 1.0, 0.0, -(e.lo.y + f * (e.hi.y - e.lo.y))});
  if ((object == PhantomObject::Linen || object == PhantomObject::Skin) && pose.lateral > 0.0) {
    const Bounds linen = boundsOf(ph[PhantomObject::Linen]);
    const double l = std::clamp(pose.lateral, 0.0, 1.0);
    planes.push_back({1.0, 0.0, 0.0, -(linen.lo.x + l * (linen.hi.x - linen.lo.x))});
  }
  return planes;
}

glm::dmat4 placePhantom(const Phantom& ph, const projection::Viewing& w, double turntableDeg) {
  return turntable(w, turntableDeg) * lieUnderWindow(w, 1.0, boundsOf(ph[PhantomObject::Linen]));
}

glm::dmat4 popupTransform(const Phantom& ph, PhantomObject object, double t) {
  t = std::clamp(t, 0.0, 1.0);
  const Bounds e = boundsOf(ph[object]);
  const Bounds linen = boundsOf(ph[PhantomObject::Linen]);
  const dvec3 centre = 0.5 * (e.lo + e.hi);
  const double scale = 1.0 + 0.5 * t;
  // After scaling about the centre the top is at centre.z + scale (hi.z - centre.z); lift
  // it to the linen's top at t = 1.
  const double topScaled = centre.z + scale * (e.hi.z - centre.z);
  const double lift = t * (linen.hi.z - topScaled);
  glm::dmat4 m(scale);
  m[3] = glm::dvec4(centre * (1.0 - scale) + dvec3(0.0, 0.0, std::max(0.0, lift)), 1.0);
  return m;
}

} // namespace scene
