// Interpolation, depth and texturing (TESTING.md, tests 8-10).
#include <catch2/catch.hpp>

#include "raster/raster_test_util.h"

using namespace rtest;

namespace {

// One clip-space triangle per draw: object vertex k is the unit vector e_k, and the
// matrix's columns are the clip vertices, so clip = exactly the given vertex.
struct ClipDraw {
  std::vector<glm::vec3> pos{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::vector<uint32_t> idx{0, 1, 2};
  std::vector<glm::vec4> colors;
  std::vector<glm::vec2> uvs;
  DrawCall draw(const glm::dvec4 v[3], DrawState s) const {
    DrawCall d;
    d.positions = pos;
    d.indices = idx;
    d.colors = colors;
    d.uvs = uvs;
    d.clipFromObject = glm::dmat4(v[0], v[1], v[2], glm::dvec4(0.0));
    d.state = s;
    return d;
  }
};

// Perspective-correct barycentrics of a pixel centre in a clip-space triangle (w > 0),
// and whether the centre is well inside (beyond the edge band).
struct Sample {
  double b[3];
  bool inside;
};

Sample sampleAt(const glm::dvec4 v[3], int W, int H, double px, double py) {
  const double sx = 2.0 * px / W - 1.0, sy = 2.0 * py / H - 1.0;
  double e[3];
  for (int k = 0; k < 3; ++k) {
    const glm::dvec3 a(v[(k + 1) % 3].x, v[(k + 1) % 3].y, v[(k + 1) % 3].w);
    const glm::dvec3 c(v[(k + 2) % 3].x, v[(k + 2) % 3].y, v[(k + 2) % 3].w);
    e[k] = glm::dot(glm::cross(a, c), glm::dvec3(sx, sy, 1.0));
  }
  const double t = e[0] + e[1] + e[2];
  Sample s{{e[0] / t, e[1] / t, e[2] / t}, true};
  // Inside, and at least 0.01 pixel from every edge (in screen terms).
  glm::dvec2 p[3];
  for (int k = 0; k < 3; ++k)
    p[k] = glm::dvec2((v[k].x / v[k].w + 1) * 0.5 * W, (v[k].y / v[k].w + 1) * 0.5 * H);
  for (int k = 0; k < 3; ++k) {
    const glm::dvec2 a = p[(k + 1) % 3], c = p[(k + 2) % 3], d = c - a;
    const double dist = (d.x * (py - a.y) - d.y * (px - a.x)) / glm::length(d);
    const double area =
        (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
    s.inside = s.inside && (area > 0 ? dist : -dist) > 0.01;
  }
  return s;
}

uint32_t channel(uint32_t rgba, int k) {
  return (rgba >> (8 * k)) & 0xFF;
}

} // namespace

TEST_CASE("perspective-correct interpolation, and screen-linear fails the same bound",
          "[raster][interpolation]") {
  const int W = 96, H = 96;
  // A floor receding from the eye: w from 1 to 12 across the triangle.
  const glm::dvec4 v[3] = {
      {-0.9, -0.9, 0.0, 1.0}, {0.9 * 12, -0.9 * 12, 0.0, 12.0}, {0.0, 0.95 * 6, 0.0, 6.0}};
  ClipDraw cd;
  cd.colors = {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}};
  DrawState s = Mesh::noDepth();
  s.shading = Shading::Gouraud;
  const Render r = render(W, H, {cd.draw(v, s)});
  double worstCorrect = 0, worstLinear = 0;
  int linearFails = 0, compared = 0;
  glm::dvec2 p[3];
  for (int k = 0; k < 3; ++k)
    p[k] = glm::dvec2((v[k].x / v[k].w + 1) * 0.5 * W, (v[k].y / v[k].w + 1) * 0.5 * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const Sample smp = sampleAt(v, W, H, x + 0.5, y + 0.5);
      if (!smp.inside)
        continue;
      ++compared;
      REQUIRE(r.fb.primitive(x, y) == 0u);
      // The attribute r is b1, g is b2 (vertex colours (0,0), (1,0), (0,1)).
      const double want[2] = {255.0 * smp.b[1], 255.0 * smp.b[2]};
      // Screen-linear barycentrics, for contrast.
      const double area =
          (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
      const double l1 =
          ((x + 0.5 - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (y + 0.5 - p[0].y)) / area;
      const double l2 =
          ((p[1].x - p[0].x) * (y + 0.5 - p[0].y) - (x + 0.5 - p[0].x) * (p[1].y - p[0].y)) / area;
      const double linear[2] = {255.0 * l1, 255.0 * l2};
      // The bound: rounding to 8 bits, plus the attribute's change over the vertex
      // snapping (at most 1/512 pixel), plus float error.
      const Sample dx = sampleAt(v, W, H, x + 1.5, y + 0.5),
                   dy = sampleAt(v, W, H, x + 0.5, y + 1.5);
      bool linearOff = false;
      for (int c = 0; c < 2; ++c) {
        const double grad =
            255.0 * std::hypot(dx.b[c + 1] - smp.b[c + 1], dy.b[c + 1] - smp.b[c + 1]);
        const double bound = 0.5 + grad / 256.0 + 1e-3;
        const double got = channel(r.fb.color(x, y), c);
        REQUIRE(std::abs(got - want[c]) <= bound);
        worstCorrect = std::max(worstCorrect, std::abs(got - want[c]) - bound);
        worstLinear = std::max(worstLinear, std::abs(linear[c] - want[c]));
        linearOff = linearOff || std::abs(std::floor(linear[c] + 0.5) - want[c]) > bound;
      }
      linearFails += linearOff;
    }
  INFO("worst margin " << worstCorrect << " LSB; screen-linear would be off by " << worstLinear);
  REQUIRE(compared > 1000);
  // The same bound rejects screen-linear interpolation on most of the triangle.
  REQUIRE(linearFails > compared / 2);
}

TEST_CASE("depth: analytic window depth for known planes, and an equal-depth second pass",
          "[raster][depth]") {
  const int W = 64, H = 64;
  const glm::dmat4 m = clipFromWindow(W, H);
  SECTION("constant and sloped planes with w = 1") {
    Mesh mesh;
    // z_ndc = -0.5 + 0.01 x + 0.005 y over the whole target (two triangles).
    auto z = [](double x, double y) { return -0.5 + 0.01 * x + 0.005 * y; };
    auto vert = [&](float x, float y) { return glm::vec3(x, y, static_cast<float>(z(x, y))); };
    mesh.triangle(vert(-4, -4), vert(70, -4), vert(70, 70));
    mesh.triangle(vert(-4, -4), vert(70, 70), vert(-4, 70));
    DrawState s;
    s.depthFunc = DepthFunc::Always;
    const Render r = render(W, H, {mesh.draw(m, s)});
    double worst = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        worst = std::max(worst, std::abs(r.fb.depth(x, y) - 0.5 * (z(x + 0.5, y + 0.5) + 1.0)));
    INFO("worst depth error " << worst);
    REQUIRE(worst < 2e-7);
  }
  SECTION("a plane in perspective: window depth from the frustum's formula") {
    // glFrustum(-1, 1, -1, 1, n = 1, f = 10); a plane facing the eye at distance 4.
    const double n = 1, f = 10, D = 4;
    glm::dmat4 P(0.0);
    P[0][0] = n;
    P[1][1] = n;
    P[2][2] = -(f + n) / (f - n);
    P[2][3] = -1;
    P[3][2] = -2 * f * n / (f - n);
    Mesh mesh;
    mesh.triangle({-8, -8, -D}, {8, -8, -D}, {8, 8, -D});
    mesh.triangle({-8, -8, -D}, {8, 8, -D}, {-8, 8, -D});
    DrawState s;
    const Render r = render(W, H, {mesh.draw(P, s)});
    const double want = 0.5 * ((f + n) / (f - n) - 2 * f * n / ((f - n) * D) + 1.0);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        REQUIRE(std::abs(r.fb.depth(x, y) - want) < 2e-7);
  }
  SECTION("the same geometry again with depth func Equal passes everywhere") {
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<float> pos(-10.0f, 74.0f), zd(-0.9f, 0.9f);
    Mesh mesh;
    for (int i = 0; i < 100; ++i)
      mesh.triangle({pos(rng), pos(rng), zd(rng)}, {pos(rng), pos(rng), zd(rng)},
                    {pos(rng), pos(rng), zd(rng)});
    DrawState first;
    first.color = glm::vec4(1, 0, 0, 1);
    DrawState second = first;
    second.depthFunc = DepthFunc::Equal;
    second.color = glm::vec4(0, 1, 0, 1);
    const Render r = render(W, H, {mesh.draw(m, first), mesh.draw(m, second)});
    const Render once = render(W, H, {mesh.draw(m, first)});
    int covered = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        if (once.fb.primitive(x, y) == kNoPrimitive)
          continue;
        ++covered;
        REQUIRE(r.fb.color(x, y) == packRgba8(0, 255, 0, 255));
      }
    REQUIRE(covered > W * H / 2);
  }
}

namespace {

Texture randomTexture(int w, int h, bool mipmapped, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<uint32_t> t(static_cast<size_t>(w) * h);
  for (uint32_t& c : t)
    c = static_cast<uint32_t>(rng()) | 0xFF000000u;
  return Texture::fromRgba8(w, h, std::move(t), mipmapped);
}

// The texel a double reference reads, with the texture's wrap mode.
uint32_t texel(const Texture::Level& l, TextureWrap wrap, long x, long y) {
  if (wrap == TextureWrap::Repeat) {
    x = ((x % l.width) + l.width) % l.width;
    y = ((y % l.height) + l.height) % l.height;
  } else {
    x = std::clamp<long>(x, 0, l.width - 1);
    y = std::clamp<long>(y, 0, l.height - 1);
  }
  return l.texels[static_cast<size_t>(y) * l.width + x];
}

double bilinearReference(const Texture::Level& l, TextureWrap wrap, double u, double v, int ch) {
  const double s = u * l.width - 0.5, t = v * l.height - 0.5;
  const long x0 = static_cast<long>(std::floor(s)), y0 = static_cast<long>(std::floor(t));
  const double fx = s - x0, fy = t - y0;
  auto c = [&](long x, long y) { return static_cast<double>(channel(texel(l, wrap, x, y), ch)); };
  return (c(x0, y0) * (1 - fx) + c(x0 + 1, y0) * fx) * (1 - fy) +
         (c(x0, y0 + 1) * (1 - fx) + c(x0 + 1, y0 + 1) * fx) * fy;
}

// A screen-aligned quad from (x0, y0) to (x1, y1) in pixels with texture coordinates
// from (u0, v0) to (u1, v1), w = 1 (so u is linear in x).
Mesh texturedQuad(float x0, float y0, float x1, float y1, float u0, float v0, float u1, float v1) {
  Mesh m;
  m.triangle({x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0});
  m.triangle({x0, y0, 0}, {x1, y1, 0}, {x0, y1, 0});
  m.uvs = {{u0, v0}, {u1, v0}, {u1, v1}, {u0, v0}, {u1, v1}, {u0, v1}};
  return m;
}

} // namespace

TEST_CASE("texturing: nearest, bilinear, wrap, clamp and mip levels", "[raster][texture]") {
  const int W = 80, H = 80;
  const glm::dmat4 m = clipFromWindow(W, H);
  DrawState s = Mesh::noDepth();
  s.shading = Shading::Textured;

  SECTION("nearest on a texel-aligned quad is exact") {
    Texture tex = randomTexture(16, 16, false, 1);
    tex.filter = TextureFilter::Nearest;
    s.texture = &tex;
    const Mesh q = texturedQuad(8, 8, 24, 24, 0, 0, 1, 1);
    const Render r = render(W, H, {q.draw(m, s)});
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i)
        REQUIRE(r.fb.color(8 + i, 8 + j) == tex.levels[0].texels[static_cast<size_t>(j) * 16 + i]);
  }

  for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::ClampToEdge}) {
    DYNAMIC_SECTION("bilinear within 1 LSB of a double reference, wrap " << int(wrap)) {
      Texture tex = randomTexture(16, 8, false, 2);
      tex.wrap = wrap;
      s.texture = &tex;
      // u from -1 to 2 over 57 pixels: magnified, crossing the edges both ways.
      const Mesh q = texturedQuad(3, 5, 60, 70, -1.0f, -0.5f, 2.0f, 1.5f);
      const Render r = render(W, H, {q.draw(m, s)});
      double worst = 0;
      for (int y = 6; y < 69; ++y)
        for (int x = 4; x < 59; ++x) {
          const double u = -1.0 + 3.0 * (x + 0.5 - 3) / 57.0, v = -0.5 + 2.0 * (y + 0.5 - 5) / 65.0;
          for (int c = 0; c < 4; ++c)
            worst = std::max(worst, std::abs(channel(r.fb.color(x, y), c) -
                                             bilinearReference(tex.levels[0], wrap, u, v, c)));
        }
      INFO("worst " << worst);
      REQUIRE(worst <= 1.0);
    }
  }

  SECTION("minified: the nearest mip level, bilinear inside it") {
    Texture tex = randomTexture(128, 128, true, 3);
    s.texture = &tex;
    // 128 texels over 32, 51.2 and 78.8 pixels: rho = 4, 2.5 and 1.62, so levels
    // log2(rho) rounded: 2, 1 and 1; over 98.5 pixels rho = 1.3: level 0.
    const struct {
      float pixels;
      int level;
    } cases[] = {{32.0f, 2}, {51.2f, 1}, {78.8f, 1}, {98.5f, 0}};
    for (const auto& c : cases) {
      INFO(c.pixels << " pixels");
      const int WW = 128;
      const Mesh q = texturedQuad(8, 8, 8 + c.pixels, 8 + c.pixels, 0, 0, 1, 1);
      const Render r = render(WW, WW, {q.draw(clipFromWindow(WW, WW), s)});
      double worst = 0;
      for (int y = 9; y < 7 + c.pixels; ++y)
        for (int x = 9; x < 7 + c.pixels; ++x) {
          const double u = (x + 0.5 - 8) / c.pixels, v = (y + 0.5 - 8) / c.pixels;
          for (int ch = 0; ch < 4; ++ch)
            worst = std::max(worst,
                             std::abs(channel(r.fb.color(x, y), ch) -
                                      bilinearReference(tex.levels[c.level], tex.wrap, u, v, ch)));
        }
      REQUIRE(worst <= 1.0);
    }
  }
}
