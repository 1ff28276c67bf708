// Clipping: vertices far outside the frustum, w near or below 0, user clip planes
// (TESTING.md, tests 5-7).
#include <numbers>

#include <catch2/catch.hpp>

#include "raster/raster_test_util.h"

using namespace rtest;

// Homogeneous reference: is the centre of pixel (i, j) covered by the clip-space
// triangle, clipped to -w <= z <= w? -1: ambiguous (within the edge band), 0 or 1.
static int referenceCoverage(const glm::dvec4 v[3], int W, int H, int i, int j) {
  const double sx = 2.0 * (i + 0.5) / W - 1.0, sy = 2.0 * (j + 0.5) / H - 1.0;
  auto edges = [&](double x, double y, double e[3]) {
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 a(v[(k + 1) % 3].x, v[(k + 1) % 3].y, v[(k + 1) % 3].w);
      const glm::dvec3 b(v[(k + 2) % 3].x, v[(k + 2) % 3].y, v[(k + 2) % 3].w);
      e[k] = glm::dot(glm::cross(a, b), glm::dvec3(x, y, 1.0));
    }
  };
  double e[3];
  edges(sx, sy, e);
  const double total = e[0] + e[1] + e[2];
  if (total == 0.0)
    return 0;
  // Signed distance in pixels to each projected edge line, and to the near/far lines.
  bool ambiguous = false;
  bool inside = true;
  const double band = 1.0 / 256 + 2e-3;
  for (int k = 0; k < 3; ++k) {
    double ex[3], ey[3];
    edges(sx + 2.0 / W, sy, ex);
    edges(sx, sy + 2.0 / H, ey);
    // e_k / total is linear-fractional; its sign changes on a line. Distance in pixels:
    const double f = e[k] / total;
    const double gx = ex[k] / (ex[0] + ex[1] + ex[2]) - f, gy = ey[k] / (ey[0] + ey[1] + ey[2]) - f;
    const double dist = f / std::max(1e-300, std::hypot(gx, gy));
    if (std::abs(dist) < band)
      ambiguous = true;
    inside = inside && f > 0.0;
  }
  auto zOverW = [&](const double* ee) {
    double z = 0, w = 0;
    for (int k = 0; k < 3; ++k) {
      z += ee[k] * v[k].z;
      w += ee[k] * v[k].w;
    }
    return z / w;
  };
  double ex[3], ey[3];
  edges(sx + 2.0 / W, sy, ex);
  edges(sx, sy + 2.0 / H, ey);
  const double z = zOverW(e), gz = std::hypot(zOverW(ex) - z, zOverW(ey) - z);
  for (double limit : {-1.0, 1.0})
    if (std::abs(z - limit) < band * gz + 1e-6)
      ambiguous = true;
  inside = inside && z >= -1.0 && z <= 1.0;
  if (ambiguous)
    return -1;
  return inside ? 1 : 0;
}

// A draw of one clip-space triangle, with its true w.
static DrawCall clipDraw(const glm::dvec4 v[3], std::vector<glm::vec3>& pos,
                         std::vector<uint32_t>& idx, glm::dmat4& m) {
  // Barycentric object space: vertex k at the unit vector e_k; the matrix's columns are
  // the clip vertices. Then clip = M (b0, b1, b2) is exactly the clip vertex k.
  pos = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  idx = {0, 1, 2};
  m = glm::dmat4(v[0], v[1], v[2], glm::dvec4(0.0));
  DrawCall d;
  d.positions = pos;
  d.indices = idx;
  d.clipFromObject = m;
  d.state = Mesh::noDepth();
  return d;
}

TEST_CASE("clip stress: vertices far outside the frustum in all 26 outside regions",
          "[raster][clip]") {
  const int W = 48, H = 40;
  std::mt19937_64 rng(30000);
  std::uniform_real_distribution<double> wDist(0.2, 16.0), inside(-0.95, 0.95);
  std::uniform_int_distribution<int> region(0, 26);
  Rasterizer rasterizer({.isa = Isa::Scalar, .threads = 1});
  int regionsSeen[27] = {};
  size_t compared = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    glm::dvec4 v[3];
    for (int k = 0; k < 3; ++k) {
      const int r = region(rng);
      regionsSeen[r]++;
      const int rx = r % 3 - 1, ry = (r / 3) % 3 - 1, rz = r / 9 - 1;
      const double w = wDist(rng);
      auto coord = [&](int side) { return side == 0 ? inside(rng) * w : side * 30000.0 * w; };
      v[k] = glm::dvec4(coord(rx), coord(ry), coord(rz), w);
    }
    std::vector<glm::vec3> pos;
    std::vector<uint32_t> idx;
    glm::dmat4 m;
    const DrawCall d = clipDraw(v, pos, idx, m);
    Framebuffer fb(W, H);
    rasterizer.draw(fb, std::span(&d, 1));
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i) {
        const int want = referenceCoverage(v, W, H, i, j);
        if (want < 0)
          continue;
        ++compared;
        INFO("trial " << trial << " pixel " << i << ", " << j);
        REQUIRE((fb.primitive(i, j) != kNoPrimitive) == (want == 1));
      }
  }
  for (int r = 0; r < 27; ++r)
    REQUIRE(regionsSeen[r] > 0);
  REQUIRE(compared > 3000u * W * H * 8 / 10); // most pixels are outside every edge band
}

TEST_CASE("w = 0, negative or denormal: no NaN or Inf written, no crash", "[raster][clip]") {
  const int W = 32, H = 32;
  const double specials[] = {0.0, -0.0, -1.0, 1e-40, -1e-40, 1e-30, 1e-10, 0.5};
  Rasterizer rasterizer({.isa = bestIsa(), .threads = 2});
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> c(-2.0, 2.0);
  for (double w0 : specials)
    for (double w1 : specials)
      for (double w2 : {0.0, 1e-40, 1.0}) {
        const glm::dvec4 v[3] = {{c(rng), c(rng), c(rng) * 0.1, w0},
                                 {c(rng), c(rng), c(rng) * 0.1, w1},
                                 {c(rng), c(rng), c(rng) * 0.1, w2}};
        std::vector<glm::vec3> pos;
        std::vector<uint32_t> idx;
        glm::dmat4 m;
        DrawCall d = clipDraw(v, pos, idx, m);
        d.state.depthTest = true;
        d.state.depthFunc = DepthFunc::Always;
        d.state.shading = Shading::Gouraud;
        const std::vector<glm::vec4> colors = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
        d.colors = colors;
        Framebuffer fb(W, H);
        rasterizer.draw(fb, std::span(&d, 1));
        for (int y = 0; y < H; ++y)
          for (int x = 0; x < W; ++x) {
            const float z = fb.depth(x, y);
            REQUIRE(std::isfinite(z));
            REQUIRE(z >= 0.0f);
            REQUIRE(z <= 1.0f);
          }
        if (w0 <= 0 && w1 <= 0 && w2 <= 0)
          for (uint8_t cov : coverage(fb))
            REQUIRE(cov == 0);
      }
}

namespace {

// A quad covering most of the target, in window coordinates.
Mesh bigQuad(int W, int H) {
  Mesh m;
  m.triangle({2, 2, 0}, {W - 2.0f, 2, 0}, {W - 2.0f, H - 2.0f, 0});
  m.triangle({2, 2, 0}, {W - 2.0f, H - 2.0f, 0}, {2, H - 2.0f, 0});
  return m;
}

} // namespace

TEST_CASE("user clip planes cut a quad into an N-gon", "[raster][clip]") {
  const int W = 64, H = 64;
  const Mesh quad = bigQuad(W, H);
  for (int n = 1; n <= kMaxClipPlanes; ++n) {
    DrawCall d = quad.draw(clipFromWindow(W, H));
    const glm::dvec2 centre(31.3, 33.1);
    const double radius = 20.0;
    std::vector<glm::dvec4> planes;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * std::numbers::pi * k / n + 0.3;
      const glm::dvec2 nrm(std::cos(a), std::sin(a));
      // keep dot(nrm, p - centre) <= radius
      planes.push_back(glm::dvec4(-nrm.x, -nrm.y, 0.0, radius + glm::dot(nrm, centre)));
      d.clipPlanes[k] = planes.back();
    }
    d.clipPlaneMask = (1u << n) - 1;
    const Render r = render(W, H, {d});
    int mismatches = 0, inside = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const glm::dvec4 p(x + 0.5, y + 0.5, 0.0, 1.0);
        bool ambiguous = std::min({x + 0.5 - 2, y + 0.5 - 2, W - 2 - x - 0.5, H - 2 - y - 0.5}) <
                         1.0 / 128; // the quad's own edges
        bool in = x + 0.5 > 2 && y + 0.5 > 2 && x + 0.5 < W - 2 && y + 0.5 < H - 2;
        for (const glm::dvec4& pl : planes) {
          const double dist = glm::dot(pl, p); // unit normal: pixels
          ambiguous = ambiguous || std::abs(dist) < 1.0 / 256 + 1e-3;
          in = in && dist >= 0;
        }
        if (ambiguous)
          continue;
        inside += in;
        mismatches += (r.fb.primitive(x, y) != kNoPrimitive) != in;
      }
    INFO(n << " planes");
    REQUIRE(mismatches == 0);
    REQUIRE(inside > 400);
  }
}

TEST_CASE("a clip plane keeps the modelview it was specified under", "[raster][clip]") {
  const int W = 64, H = 64;
  const Mesh quad = bigQuad(W, H);
  // Specified under a modelview that shifts 10 pixels right: x >= 20 in its object
  // space is x >= 30 in eye space.
  glm::dmat4 shift(1.0);
  shift[3][0] = 10.0;
  const glm::dvec4 eyePlane = specifyClipPlane(glm::dvec4(1, 0, 0, -20), shift);
  // Drawn under another modelview (a shift of 4 pixels right and 5 up); eye space =
  // window space. Evaluated in the draw's object space instead, the cut would be at 34.
  glm::dmat4 up(1.0);
  up[3][0] = 4.0;
  up[3][1] = 5.0;
  DrawCall d = quad.draw(clipFromWindow(W, H) * up);
  d.eyeFromObject = up;
  d.clipPlanes[0] = eyePlane;
  d.clipPlaneMask = 1;
  const Render r = render(W, H, {d});
  for (int y = 10; y < H - 10; ++y) {
    REQUIRE(r.fb.primitive(29, y) == kNoPrimitive);
    REQUIRE(r.fb.primitive(30, y) != kNoPrimitive);
  }
}

TEST_CASE("doubling w changes nothing", "[raster][clip]") {
  const int W = 64, H = 48;
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<float> pos(-20.0f, 80.0f), z(-1.5f, 1.5f);
  Mesh mesh;
  for (int i = 0; i < 200; ++i)
    mesh.triangle({pos(rng), pos(rng), z(rng)}, {pos(rng), pos(rng), z(rng)},
                  {pos(rng), pos(rng), z(rng)});
  mesh.colors.assign(mesh.positions.size(), glm::vec4(0.2f, 0.9f, 0.4f, 1.0f));
  for (size_t i = 0; i < mesh.colors.size(); ++i)
    mesh.colors[i].r = static_cast<float>(i % 7) / 7.0f;
  DrawState s;
  s.shading = Shading::Gouraud;
  DrawCall a = mesh.draw(clipFromWindow(W, H), s);
  a.clipPlanes[0] = glm::dvec4(1, 0.3, 0, -10);
  a.clipPlaneMask = 1;
  DrawCall b = a;
  b.clipFromObject = 2.0 * a.clipFromObject;
  const Render ra = render(W, H, {a}), rb = render(W, H, {b});
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      REQUIRE(ra.fb.primitive(x, y) == rb.fb.primitive(x, y));
      REQUIRE(ra.fb.color(x, y) == rb.fb.color(x, y));
      REQUIRE(ra.fb.depth(x, y) == rb.fb.depth(x, y));
    }
}
