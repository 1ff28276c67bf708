// The phantom: Table 1's triangle counts, closed and outward-oriented objects, nesting,
// peeling and the turntable.
#include <map>

#include <catch2/catch.hpp>

#include <projection/site.h>
#include <raster/draw.h>
#include <raster/pipeline.h>
#include <scene/phantom.h>

using namespace scene;

namespace {

const Phantom& paperPhantom() {
  static const Phantom p = makePhantom();
  return p;
}

// Signed volume: positive for a closed, outward-oriented mesh.
double signedVolume(const Mesh& m) {
  double v = 0.0;
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    const glm::dvec3 a(m.positions[m.indices[t]]), b(m.positions[m.indices[t + 1]]),
        c(m.positions[m.indices[t + 2]]);
    v += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  return v;
}

// Whether p is inside the closed mesh: the parity of crossings of a ray.
bool inside(const Mesh& m, const glm::dvec3& p) {
  const glm::dvec3 dir = glm::normalize(glm::dvec3(0.5773, 0.2113, 0.7887)); // off every axis
  int crossings = 0;
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    const glm::dvec3 a(m.positions[m.indices[t]]), b(m.positions[m.indices[t + 1]]),
        c(m.positions[m.indices[t + 2]]);
    // Moller-Trumbore.
    const glm::dvec3 e1 = b - a, e2 = c - a, pv = glm::cross(dir, e2);
    const double det = glm::dot(e1, pv);
    if (std::abs(det) < 1e-18)
      continue;
    const glm::dvec3 tv = p - a;
    const double u = glm::dot(tv, pv) / det;
    if (u < 0 || u > 1)
      continue;
    const glm::dvec3 qv = glm::cross(tv, e1);
    const double v = glm::dot(dir, qv) / det;
    if (v < 0 || u + v > 1)
      continue;
    if (glm::dot(e2, qv) / det > 0)
      ++crossings;
  }
  return crossings % 2 == 1;
}

} // namespace

TEST_CASE("the phantom has Table 1's triangle counts", "[scene][phantom]") {
  const Phantom& p = paperPhantom();
  uint64_t total = 0;
  for (const PhantomObjectInfo& info : phantomObjects()) {
    const uint64_t n = p[info.object].triangles();
    INFO(info.name << ": " << n << " triangles, Table 1 says " << info.paperTriangles);
    REQUIRE(std::abs(static_cast<double>(n) - info.paperTriangles) <= 0.01 * info.paperTriangles);
    total += n;
  }
  REQUIRE(total == p.triangles());
  REQUIRE(std::abs(static_cast<double>(total) - kPaperTriangles) <= 0.001 * kPaperTriangles);
  // Other budgets scale every object.
  const Phantom small = makePhantom(kPaperTriangles / 8);
  REQUIRE(std::abs(static_cast<double>(small.triangles()) - kPaperTriangles / 8.0) <
          0.02 * kPaperTriangles / 8.0);
  const Phantom big = makePhantom(1 << 18); // above some objects' surfaces: supersampled
  REQUIRE(std::abs(static_cast<double>(big.triangles()) - (1 << 18)) < 0.01 * (1 << 18));
}

TEST_CASE("every phantom object is closed and consistently oriented outwards", "[scene][phantom]") {
  const Phantom& p = paperPhantom();
  for (const PhantomObjectInfo& info : phantomObjects()) {
    INFO(info.name);
    const Mesh& m = p[info.object];
    // Each directed edge exactly once, and its reverse exactly once.
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (size_t t = 0; t < m.indices.size(); t += 3)
      for (int k = 0; k < 3; ++k)
        ++edges[{m.indices[t + k], m.indices[t + (k + 1) % 3]}];
    for (const auto& [e, count] : edges) {
      REQUIRE(count == 1);
      REQUIRE(edges.count({e.second, e.first}) == 1);
    }
    REQUIRE(signedVolume(m) > 0.0);
    REQUIRE(m.normals.size() == m.positions.size());
  }
}

TEST_CASE("the phantom is nested as a body: organs and bones inside skin, skin inside linen",
          "[scene][phantom]") {
  const Phantom& p = paperPhantom();
  const Phantom coarse = makePhantom(kPaperTriangles / 4); // a coarser mesh is a stricter test
  for (const Phantom* ph : {&p, &coarse})
    for (const PhantomObjectInfo& info : phantomObjects()) {
      if (info.object == PhantomObject::Linen)
        continue;
      const Mesh& m = (*ph)[info.object];
      for (size_t i = 0; i < m.positions.size(); i += 7) {
        const glm::dvec3 q(m.positions[i]);
        INFO(info.name << " vertex " << i);
        REQUIRE(inside((*ph)[PhantomObject::Linen], q));
        if (info.object != PhantomObject::Skin)
          REQUIRE(inside((*ph)[PhantomObject::Skin], q));
      }
    }
  // A child of about a metre, lying on its back on the table (back at z = 0).
  double lo = 1e9, hi = -1e9, back = 1e9;
  for (const glm::vec3& v : p[PhantomObject::Skin].positions) {
    lo = std::min(lo, double(v.y));
    hi = std::max(hi, double(v.y));
    back = std::min(back, double(v.z));
  }
  REQUIRE(hi - lo > 0.95);
  REQUIRE(hi - lo < 1.1);
  REQUIRE(std::abs(back) < 0.005);
}

namespace {

// Renders one object from straight above (orthographic, body frame: x across, y up the
// image) and returns its coverage, row-major bottom-up, 0.5 mm per pixel... 2.5 mm.
struct TopView {
  int W = 160, H = 440;
  double x0 = -0.2, y0 = -0.55, scale = 0.0025; // metres per pixel
  glm::dmat4 clipFromBody() const {
    glm::dmat4 m(1.0);
    m[0][0] = 2.0 / (W * scale);
    m[1][1] = 2.0 / (H * scale);
    m[2][2] = -1.0; // look down -z: higher z is nearer
    m[3] = glm::dvec4(-1.0 - 2.0 * x0 / (W * scale), -1.0 - 2.0 * y0 / (H * scale), 0.0, 1.0);
    return m;
  }
  std::vector<uint8_t> render(const Mesh& mesh, const std::vector<glm::dvec4>& planes) const {
    raster::DrawCall d;
    d.positions = mesh.positions;
    d.indices = mesh.indices;
    d.clipFromObject = clipFromBody();
    for (size_t k = 0; k < planes.size(); ++k) {
      d.clipPlanes[k] = planes[k];
      d.clipPlaneMask |= 1u << k;
    }
    raster::Framebuffer fb(W, H);
    raster::Rasterizer r({.isa = raster::bestIsa(), .threads = 1});
    r.draw(fb, std::span(&d, 1));
    std::vector<uint8_t> c(static_cast<size_t>(W) * H);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        c[static_cast<size_t>(y) * W + x] = fb.primitive(x, y) != raster::kNoPrimitive;
    return c;
  }
  double bodyY(int row) const { return y0 + (row + 0.5) * scale; }
  std::vector<uint32_t> primitives(const Mesh& mesh) const {
    raster::DrawCall d;
    d.positions = mesh.positions;
    d.indices = mesh.indices;
    d.clipFromObject = clipFromBody();
    raster::Framebuffer fb(W, H);
    raster::Rasterizer({.isa = raster::bestIsa(), .threads = 1}).draw(fb, std::span(&d, 1));
    std::vector<uint32_t> c(static_cast<size_t>(W) * H);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        c[static_cast<size_t>(y) * W + x] = fb.primitive(x, y);
    return c;
  }
};

// Whether triangle t straddles the cut y = cut and the centre of pixel (x, y) is within
// 1/128 pixel of one of its edges in the top view.
bool nearCutEdge(const TopView& v, const Mesh& m, uint32_t t, int x, int y, double cut) {
  glm::dvec2 q[3];
  bool below = false, above = false;
  for (int k = 0; k < 3; ++k) {
    const glm::vec3 p = m.positions[m.indices[3 * size_t(t) + k]];
    below = below || p.y < cut, above = above || p.y >= cut;
    q[k] = {(p.x - v.x0) / v.scale, (p.y - v.y0) / v.scale};
  }
  const glm::dvec2 c(x + 0.5, y + 0.5);
  double nearest = 1e9;
  for (int k = 0; k < 3; ++k) {
    const glm::dvec2 a = q[k], e = q[(k + 1) % 3] - a;
    const double l = std::clamp(glm::dot(c - a, e) / glm::dot(e, e), 0.0, 1.0);
    nearest = std::min(nearest, glm::length(c - (a + l * e)));
  }
  return below && above && nearest < 1.0 / 128;
}

} // namespace

TEST_CASE("peeling: 0 shows the whole layer, 1 none, 0.5 cuts at the axis midpoint",
          "[scene][phantom]") {
  const Phantom& p = paperPhantom();
  const TopView view;
  for (PhantomObject o : {PhantomObject::Linen, PhantomObject::Skin, PhantomObject::Chest}) {
    INFO(phantomObjects()[static_cast<size_t>(o)].name);
    const Mesh& m = p[o];
    double lo = 1e9, hi = -1e9;
    for (const glm::vec3& v : m.positions) {
      lo = std::min(lo, double(v.y));
      hi = std::max(hi, double(v.y));
    }
    PhantomPose pose;
    const auto whole = view.render(m, {});
    const std::vector<uint32_t> firstPrimitive = view.primitives(m);
    int onCutEdges = 0;
    pose.peel[static_cast<size_t>(o)] = 0.0;
    REQUIRE(view.render(m, peelPlanes(p, o, pose)) == whole);
    pose.peel[static_cast<size_t>(o)] = 1.0;
    for (uint8_t c : view.render(m, peelPlanes(p, o, pose)))
      REQUIRE(c == 0);
    pose.peel[static_cast<size_t>(o)] = 0.5;
    const auto half = view.render(m, peelPlanes(p, o, pose));
    const double mid = 0.5 * (lo + hi);
    int kept = 0;
    for (int y = 0; y < view.H; ++y)
      for (int x = 0; x < view.W; ++x) {
        const size_t i = static_cast<size_t>(y) * view.W + x;
        const double by = view.bodyY(y);
        if (by < mid - view.scale)
          REQUIRE(half[i] == 0); // peeled away
        if (by > mid + view.scale && half[i] != whole[i]) {
          // Untouched, but for a pixel centre on the edge of a triangle that the plane
          // cuts: the clipper's new vertex snaps to the 1/256-pixel grid, which may move
          // the edge by that much (docs/raster.md).
          INFO("pixel " << x << ", " << y);
          REQUIRE(whole[i] == 1);
          REQUIRE(nearCutEdge(view, m, firstPrimitive[i], x, y, -peelPlanes(p, o, pose)[0].w));
          ++onCutEdges;
        }
        kept += half[i];
      }
    REQUIRE(kept > 0);
    REQUIRE(onCutEdges <= 2);
  }
}

TEST_CASE("the peel planes turn with the turntable", "[scene][phantom]") {
  const Phantom& p = paperPhantom();
  const projection::SiteProjection sp = projection::projectSite(projection::defaultSite());
  const projection::Viewing& v = sp.viewing;
  PhantomPose pose;
  pose.peel[static_cast<size_t>(PhantomObject::Linen)] = 0.5;
  const auto planes = peelPlanes(p, PhantomObject::Linen, pose);
  REQUIRE(planes.size() == 1);
  for (double deg : {0.0, 30.0, 90.0, 200.0}) {
    const glm::dmat4 worldFromBody = placePhantom(p, v, deg);
    const glm::dmat4 eyeFromBody = v.viewFromWorld * worldFromBody;
    // GL semantics: the plane is given in the body frame under the modelview eyeFromBody.
    const glm::dvec4 eyePlane = raster::specifyClipPlane(planes[0], eyeFromBody);
    // The plane's normal in the world is the body axis turned by the turntable.
    const double a = glm::radians(deg);
    const glm::dvec3 axis = -std::sin(a) * v.h + std::cos(a) * v.u;
    const glm::dvec3 normalWorld =
        glm::transpose(glm::dmat3(v.viewFromWorld)) * glm::dvec3(eyePlane);
    REQUIRE(glm::length(glm::normalize(normalWorld) - axis) < 1e-12);
    // And the body point on the cut stays on the cut in eye space.
    const glm::dvec4 onCut(0.03, -planes[0].w, 0.05, 1.0);
    REQUIRE(std::abs(glm::dot(eyePlane, eyeFromBody * onCut)) < 1e-12);
  }
}

TEST_CASE("pop-up lifts and enlarges an object, up to the window plane", "[scene][phantom]") {
  const Phantom& p = paperPhantom();
  const glm::dmat4 none = popupTransform(p, PhantomObject::Liver, 0.0);
  REQUIRE(none == glm::dmat4(1.0));
  const glm::dmat4 full = popupTransform(p, PhantomObject::Liver, 1.0);
  double top = -1e9, linenTop = -1e9;
  for (const glm::vec3& q : p[PhantomObject::Liver].positions)
    top = std::max(top, (full * glm::dvec4(glm::dvec3(q), 1.0)).z);
  for (const glm::vec3& q : p[PhantomObject::Linen].positions)
    linenTop = std::max(linenTop, double(q.z));
  REQUIRE(std::abs(top - linenTop) < 1e-9);
  REQUIRE(full[0][0] == 1.5);
}
