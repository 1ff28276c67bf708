// The phantom: every object is built from closed "rings" surfaces (a UV sphere's
// topology: two poles and rings of equal size), 2 s (k - 1) triangles for s slices and
// k segments, with s and k chosen to meet the object's budget.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include <raster/framebuffer.h>
#include <scene/instance.h>
#include <scene/phantom.h>

namespace scene {
namespace {

using glm::dvec3;

// A ring surface: at parameter t in [0, 1] along the axis, the ring centred at
// centre(t) with half-axes rx(t) along x and rz(t) along z, in the plane y = y(t).
struct RingShape {
  std::function<double(double)> y, rx, rz, cx, cz;
};

// Slices s and segments k with 2 s (k - 1) as near `target` as possible, keeping the
// ring spacing and the slice width in a sensible ratio (aspect = slices per segment).
std::pair<int, int> chooseResolution(uint64_t target, double aspect) {
  target = std::max<uint64_t>(target, 6);
  std::pair<int, int> best{3, 2};
  double bestError = std::numeric_limits<double>::infinity();
  for (int s = 3; s <= 4096; ++s) {
    const double kf = static_cast<double>(target) / (2.0 * s) + 1.0;
    for (int k : {static_cast<int>(std::floor(kf)), static_cast<int>(std::ceil(kf))}) {
      if (k < 2)
        continue;
      const double ratio = s / static_cast<double>(k - 1);
      if (ratio < aspect / 2.5 || ratio > aspect * 2.5)
        continue;
      const double err = std::abs(2.0 * s * (k - 1) - static_cast<double>(target));
      if (err < bestError) {
        bestError = err;
        best = {s, k};
      }
    }
  }
  return best;
}

// Appends the ring surface, outward oriented, with normals from the positions.
void addRings(Mesh& m, const RingShape& f, int s, int k, std::vector<glm::vec2>* uvs) {
  const uint32_t base = static_cast<uint32_t>(m.positions.size());
  auto point = [&](double t, double theta) {
    return dvec3(f.cx(t) + f.rx(t) * std::cos(theta), f.y(t), f.cz(t) + f.rz(t) * std::sin(theta));
  };
  m.positions.push_back(glm::vec3(point(0.0, 0.0))); // pole at t = 0
  if (uvs)
    uvs->push_back({0.0f, 0.0f});
  for (int i = 1; i < k; ++i)
    for (int j = 0; j < s; ++j) {
      const double t = static_cast<double>(i) / k, theta = 2.0 * std::numbers::pi * j / s;
      m.positions.push_back(glm::vec3(point(t, theta)));
      if (uvs)
        uvs->push_back({static_cast<float>(2.0 * j / s), static_cast<float>(4.0 * t)});
    }
  m.positions.push_back(glm::vec3(point(1.0, 0.0))); // pole at t = 1
  if (uvs)
    uvs->push_back({0.0f, 4.0f});
  const uint32_t top = base + 1 + static_cast<uint32_t>((k - 1) * s);
  auto ring = [&](int i, int j) { return base + 1 + static_cast<uint32_t>((i - 1) * s + (j % s)); };
  // Orientation: y grows with t, theta turns from +x to +z; (dP/dt) x (dP/dtheta) points out.
  for (int j = 0; j < s; ++j)
    m.indices.insert(m.indices.end(), {base, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < k; ++i)
    for (int j = 0; j < s; ++j) {
      const uint32_t a = ring(i, j), b = ring(i, j + 1), c = ring(i + 1, j), d = ring(i + 1, j + 1);
      m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
    }
  for (int j = 0; j < s; ++j)
    m.indices.insert(m.indices.end(), {top, ring(k - 1, j + 1), ring(k - 1, j)});
}

// An ellipsoid with the given centre and half-axes, its axis along y.
RingShape ellipsoid(dvec3 c, dvec3 r) {
  return {[=](double t) { return c.y - r.y * std::cos(std::numbers::pi * t); },
          [=](double t) { return r.x * std::sin(std::numbers::pi * t); },
          [=](double t) { return r.z * std::sin(std::numbers::pi * t); },
          [=](double) { return c.x; }, [=](double) { return c.z; }};
}

// A limb between y0 and y1 (at x, z), radius r, with rounded ends.
RingShape limb(double x, double z, double y0, double y1, double r) {
  if (y0 > y1) // rings run up the y axis, which keeps the faces turned outwards
    std::swap(y0, y1);
  return {[=](double t) { return y0 + (y1 - y0) * t; },
          [=](double t) { return r * std::pow(std::sin(std::numbers::pi * t), 0.3); },
          [=](double t) { return r * std::pow(std::sin(std::numbers::pi * t), 0.3); },
          [=](double) { return x; }, [=](double) { return z; }};
}

// The body's outline along its axis: y, half-width, half-thickness (skin).
struct ProfilePoint {
  double y, a, b;
};
constexpr ProfilePoint kSkinProfile[] = {
    {-0.520, 0.060, 0.040}, {-0.500, 0.070, 0.045}, {-0.470, 0.085, 0.050}, {-0.300, 0.100, 0.058},
    {-0.150, 0.120, 0.065}, {-0.080, 0.170, 0.075}, {0.050, 0.175, 0.078},  {0.250, 0.180, 0.080},
    {0.300, 0.160, 0.075},  {0.325, 0.080, 0.060},  {0.345, 0.090, 0.080},  {0.400, 0.095, 0.088},
    {0.460, 0.090, 0.085},  {0.520, 0.075, 0.075}};

ProfilePoint profileAt(double y) {
  const auto* p = kSkinProfile;
  const size_t n = std::size(kSkinProfile);
  if (y <= p[0].y)
    return p[0];
  for (size_t i = 1; i < n; ++i)
    if (y <= p[i].y) {
      const double l = (y - p[i - 1].y) / (p[i].y - p[i - 1].y);
      const double f = 0.5 - 0.5 * std::cos(std::numbers::pi * l); // no kinks between points
      return {y, p[i - 1].a + f * (p[i].a - p[i - 1].a), p[i - 1].b + f * (p[i].b - p[i - 1].b)};
    }
  return p[n - 1];
}

// Skin (offset 0) and linen (offset > 0): cross-sections centred at z = b_skin(y), so the
// skin rests on its back at z = 0 and the linen wraps around it.
RingShape body(double offset) {
  const double y0 = kSkinProfile[0].y - offset, y1 = std::end(kSkinProfile)[-1].y + offset;
  auto yAt = [=](double t) { return y0 + (y1 - y0) * t; };
  auto clampY = [](double y) {
    return std::clamp(y, kSkinProfile[0].y, std::end(kSkinProfile)[-1].y);
  };
  auto grow = [=](double t, double skin) {
    // Round the ends off: elliptic caps over the last kCap metres at each end.
    constexpr double kCap = 0.05;
    const double e = std::min(yAt(t) - y0, y1 - yAt(t)) / kCap;
    const double cap = e >= 1.0 ? 1.0 : std::sqrt(std::max(0.0, 1.0 - (1.0 - e) * (1.0 - e)));
    return (skin + offset) * cap;
  };
  return {yAt, [=](double t) { return grow(t, profileAt(clampY(yAt(t))).a); },
          [=](double t) { return grow(t, profileAt(clampY(yAt(t))).b); },
          [](double) { return 0.0; }, [=](double t) { return profileAt(clampY(yAt(t))).b; }};
}

struct Part {
  RingShape shape;
  double aspect; // slices per segment
};

std::vector<Part> partsOf(PhantomObject o) {
  switch (o) {
  case PhantomObject::Skull:
    return {{ellipsoid({0, 0.40, 0.088}, {0.070, 0.075, 0.068}), 1.6}};
  case PhantomObject::Arms:
    return {{limb(-0.125, 0.06, 0.29, -0.08, 0.022), 0.3},
            {limb(0.125, 0.06, 0.29, -0.08, 0.022), 0.3}};
  case PhantomObject::LegUpper:
    return {{limb(-0.05, 0.05, -0.12, -0.27, 0.030), 0.8},
            {limb(0.05, 0.05, -0.12, -0.27, 0.030), 0.8}};
  case PhantomObject::Knee:
    return {{ellipsoid({-0.047, -0.29, 0.05}, {0.028, 0.024, 0.028}), 2.0},
            {ellipsoid({0.047, -0.29, 0.05}, {0.028, 0.024, 0.028}), 2.0}};
  case PhantomObject::LegLower:
    return {{limb(-0.045, 0.05, -0.31, -0.47, 0.022), 0.7},
            {limb(0.045, 0.05, -0.31, -0.47, 0.022), 0.7}};
  case PhantomObject::Chest:
    return {{ellipsoid({0, 0.19, 0.085}, {0.110, 0.110, 0.060}), 2.0}};
  case PhantomObject::Spine:
    return {{limb(0, 0.035, -0.12, 0.31, 0.015), 0.25}};
  case PhantomObject::Liver:
    return {{ellipsoid({-0.04, 0.08, 0.08}, {0.070, 0.045, 0.035}), 2.0}};
  case PhantomObject::Heart:
    return {{ellipsoid({0.02, 0.21, 0.09}, {0.030, 0.035, 0.025}), 2.0}};
  case PhantomObject::Skin:
    return {{body(0.0), 0.6}};
  case PhantomObject::Linen:
    return {{body(0.015), 0.6}};
  }
  return {};
}

constexpr Material kBone{"bone", {0.89f, 0.85f, 0.74f, 1.0f}};
constexpr Material kRibs{"bone", {0.84f, 0.80f, 0.68f, 1.0f}};
constexpr Material kDriedSkin{"dried skin", {0.55f, 0.38f, 0.22f, 1.0f}};
constexpr Material kLinen{"linen", {0.95f, 0.92f, 0.84f, 1.0f}, true};
constexpr Material kLiver{"liver", {0.45f, 0.18f, 0.12f, 1.0f}};
constexpr Material kHeart{"heart", {0.62f, 0.14f, 0.13f, 1.0f}};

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

uint64_t Phantom::triangles() const {
  uint64_t n = 0;
  for (const Mesh& m : meshes)
    n += m.triangles();
  return n;
}

Phantom makePhantom(uint64_t totalTriangles) {
  Phantom ph;
  for (const PhantomObjectInfo& info : phantomObjects()) {
    const double share = static_cast<double>(info.paperTriangles) / kPaperTriangles;
    const uint64_t budget =
        static_cast<uint64_t>(std::llround(share * static_cast<double>(totalTriangles)));
    Mesh& m = ph.meshes[static_cast<size_t>(info.object)];
    const std::vector<Part> parts = partsOf(info.object);
    for (const Part& p : parts) {
      const auto [s, k] = chooseResolution(budget / parts.size(), p.aspect);
      addRings(m, p.shape, s, k, info.object == PhantomObject::Linen ? &ph.linenUvs : nullptr);
    }
    computeNormals(m);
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
