// Coverage: the fill convention, exactly-once, the int64 reference rasteriser, pixel
// invariance and degenerate input (TESTING.md, tests 1-4 and 12).
#include <algorithm>
#include <numbers>
#include <utility>

#include <catch2/catch.hpp>

#include "raster/raster_test_util.h"

using namespace rtest;

TEST_CASE("fill convention: eight micro-triangles around a pixel centre, exactly one covers it",
          "[raster][fill]") {
  const int W = 32, H = 32;
  const glm::dmat4 m = clipFromWindow(W, H);
  for (int ox = -1; ox <= 1; ++ox)
    for (int oy = -1; oy <= 1; ++oy)
      for (bool clockwise : {false, true}) {
        // The shared vertex on the centre of pixel (16, 16), or one sub-pixel off it.
        const int64_t cx = 16 * kSub + kSub / 2 + ox, cy = 16 * kSub + kSub / 2 + oy;
        Mesh mesh;
        for (int k = 0; k < 8; ++k) {
          auto ring = [&](int j) {
            const double a = j * std::numbers::pi / 4.0;
            return sub(cx + std::llround(300 * std::cos(a)), cy + std::llround(300 * std::sin(a)));
          };
          if (clockwise)
            mesh.triangle(sub(cx, cy), ring(k + 1), ring(k));
          else
            mesh.triangle(sub(cx, cy), ring(k), ring(k + 1));
        }
        const auto count = countBuffer(W, H, mesh, m);
        INFO("offset " << ox << ", " << oy << (clockwise ? " clockwise" : ""));
        REQUIRE(count[16 * W + 16] == 1);
        for (int c : count)
          REQUIRE(c <= 1);
      }
}

TEST_CASE("exactly once: quads, fans and a circle cover every pixel at most once",
          "[raster][fill]") {
  const int W = 48, H = 40;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> wDist(0.2, 16.0);

  SECTION("quads, both windings, projected with random w, and larger than the viewport") {
    for (int trial = 0; trial < 40; ++trial) {
      // A convex quad: four points on an ellipse, in angular order.
      std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
      double a[4] = {angle(rng), angle(rng), angle(rng), angle(rng)};
      std::sort(a, a + 4);
      const double big = trial < 30 ? 1.0 : 3.0; // the last ten are larger than the viewport
      const glm::vec2 c(24.0f + (trial % 5), 20.0f - (trial % 3));
      std::vector<glm::vec2> v;
      for (double t : a)
        v.push_back(c + glm::vec2(big * 21.0 * std::cos(t), big * 18.0 * std::sin(t)));
      // Clip coordinates (x w, y w, 0, w) carried by an object position (x w, y w, w).
      glm::dmat4 m(0.0);
      m[0] = glm::dvec4(2.0 / W, 0, 0, 0);
      m[1] = glm::dvec4(0, 2.0 / H, 0, 0);
      m[2] = glm::dvec4(-1.0, -1.0, 0, 1.0);
      Mesh mesh;
      glm::vec3 p[4];
      for (int k = 0; k < 4; ++k) {
        const float w = static_cast<float>(wDist(rng));
        p[k] = glm::vec3(v[k].x * w, v[k].y * w, w);
      }
      const bool reversed = trial % 2 == 1;
      if (reversed) {
        mesh.triangle(p[0], p[2], p[1]);
        mesh.triangle(p[0], p[3], p[2]);
      } else {
        mesh.triangle(p[0], p[1], p[2]);
        mesh.triangle(p[0], p[2], p[3]);
      }
      const auto count = countBuffer(W, H, mesh, m);
      for (int cnt : count)
        REQUIRE(cnt <= 1);
      // Inside the quad, away from its outline, exactly once.
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          const glm::vec2 s(x + 0.5f, y + 0.5f);
          bool inside = true;
          for (int k = 0; k < 4; ++k) {
            const glm::vec2 va = v[k], vb = v[(k + 1) % 4];
            const glm::vec2 e = vb - va;
            const float side = (e.x * (s.y - va.y) - e.y * (s.x - va.x)) / glm::length(e);
            inside = inside && side > 0.01f;
          }
          if (inside)
            REQUIRE(count[static_cast<size_t>(y) * W + x] == 1);
        }
    }
  }

  SECTION("triangle fans around the perimeter and a circle") {
    const glm::dmat4 m = clipFromWindow(W, H);
    // A fan from the centre to points along the viewport's border, beyond it.
    Mesh fan;
    std::vector<glm::vec3> border;
    for (int i = 0; i < 12; ++i)
      border.push_back(glm::vec3(-3.0f + i * (W + 6) / 12.0f, -3.0f, 0.0f));
    for (int i = 0; i < 12; ++i)
      border.push_back(glm::vec3(W + 3.0f, -3.0f + i * (H + 6) / 12.0f, 0.0f));
    for (int i = 0; i < 12; ++i)
      border.push_back(glm::vec3(W + 3.0f - i * (W + 6) / 12.0f, H + 3.0f, 0.0f));
    for (int i = 0; i < 12; ++i)
      border.push_back(glm::vec3(-3.0f, H + 3.0f - i * (H + 6) / 12.0f, 0.0f));
    const glm::vec3 centre(W * 0.37f, H * 0.61f, 0.0f);
    for (size_t i = 0; i < border.size(); ++i)
      fan.triangle(centre, border[i], border[(i + 1) % border.size()]);
    for (int c : countBuffer(W, H, fan, m))
      REQUIRE(c == 1);

    Mesh circle;
    const glm::vec3 o(23.3f, 19.7f, 0.0f);
    const int n = 64;
    for (int i = 0; i < n; ++i) {
      const double a0 = 2 * std::numbers::pi * i / n, a1 = 2 * std::numbers::pi * (i + 1) / n;
      circle.triangle(o, o + glm::vec3(17.0 * std::cos(a0), 17.0 * std::sin(a0), 0),
                      o + glm::vec3(17.0 * std::cos(a1), 17.0 * std::sin(a1), 0));
    }
    const auto count = countBuffer(W, H, circle, m);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const double r = std::hypot(x + 0.5 - o.x, y + 0.5 - o.y);
        const int c = count[static_cast<size_t>(y) * W + x];
        REQUIRE(c <= 1);
        if (r < 16.5)
          REQUIRE(c == 1);
      }
  }
}

TEST_CASE("the int64 reference rasteriser agrees bit for bit", "[raster][fill]") {
  const int W = 160, H = 128;
  const glm::dmat4 m = clipFromWindow(W, H);
  std::mt19937_64 rng(7);
  std::vector<RefTriangle> tris;
  // Random snapped triangles of every size, anywhere (also partly off the target)...
  for (int i = 0; i < 100000; ++i) {
    std::uniform_int_distribution<int64_t> centre(-8 * kSub, (W + 8) * kSub);
    const int64_t size = (i % 10 == 0 ? 60 : 6) * kSub;
    std::uniform_int_distribution<int64_t> off(-size, size);
    const int64_t cx = centre(rng),
                  cy = std::uniform_int_distribution<int64_t>(-8 * kSub, (H + 8) * kSub)(rng);
    tris.push_back({{cx + off(rng), cx + off(rng), cx + off(rng)},
                    {cy + off(rng), cy + off(rng), cy + off(rng)}});
  }
  // ... and micro-triangles through pixel centres, shifted by -1, 0 or +1 sub-pixel.
  for (int i = 0; i < 20000; ++i) {
    const int64_t px = std::uniform_int_distribution<int64_t>(0, W - 1)(rng) * kSub + kSub / 2;
    const int64_t py = std::uniform_int_distribution<int64_t>(0, H - 1)(rng) * kSub + kSub / 2;
    std::uniform_int_distribution<int64_t> shift(-1, 1), far(-400, 400);
    RefTriangle t;
    t.x[0] = px + shift(rng);
    t.y[0] = py + shift(rng);
    t.x[1] = px + far(rng);
    t.y[1] = py + shift(rng);
    t.x[2] = px + shift(rng);
    t.y[2] = py + far(rng);
    tris.push_back(t);
  }
  Mesh mesh;
  for (const RefTriangle& t : tris)
    mesh.triangle(sub(t.x[0], t.y[0]), sub(t.x[1], t.y[1]), sub(t.x[2], t.y[2]));

  // Draw in batches, each in a cleared target, so that every triangle is compared.
  const size_t batch = 2000;
  std::vector<uint32_t> want(static_cast<size_t>(W) * H);
  size_t differences = 0;
  for (size_t first = 0; first < tris.size(); first += batch) {
    Mesh part;
    const size_t last = std::min(tris.size(), first + batch);
    part.positions.assign(mesh.positions.begin() + 3 * first, mesh.positions.begin() + 3 * last);
    for (uint32_t k = 0; k < 3 * (last - first); ++k)
      part.indices.push_back(k);
    const Render r = render(W, H, {part.draw(m)}, {.isa = bestIsa(), .threads = 2});
    std::fill(want.begin(), want.end(), kNoPrimitive);
    for (size_t t = first; t < last; ++t) { // the last triangle to cover a pixel wins
      // A covered pixel's centre lies in the triangle's bounding box: the reference is asked
      // of those pixels (and one more all round), not of the whole target.
      const RefTriangle& tri = tris[t];
      auto pixels = [](const int64_t* v, int n) {
        const int64_t lo = std::min({v[0], v[1], v[2]}), hi = std::max({v[0], v[1], v[2]});
        const auto from = static_cast<int>(std::max<int64_t>(0, lo / kSub - 1));
        const auto end = static_cast<int>(std::min<int64_t>(n, hi / kSub + 2));
        return std::pair{from, end};
      };
      const auto [i0, i1] = pixels(tri.x, W);
      const auto [j0, j1] = pixels(tri.y, H);
      for (int j = j0; j < j1; ++j)
        for (int i = i0; i < i1; ++i)
          if (refCovers(tri, i, j))
            want[static_cast<size_t>(j) * W + i] = static_cast<uint32_t>(t - first);
    }
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i)
        differences += r.fb.primitive(i, j) != want[static_cast<size_t>(j) * W + i];
  }
  REQUIRE(differences == 0);
}

TEST_CASE("invariance: moving by whole pixels moves the image exactly", "[raster][fill]") {
  const int W = 64, H = 64;
  std::mt19937_64 rng(4);
  std::uniform_int_distribution<int64_t> pos(4 * kSub, 40 * kSub);
  Mesh mesh;
  for (int i = 0; i < 30; ++i)
    mesh.triangle(sub(pos(rng), pos(rng)), sub(pos(rng), pos(rng)), sub(pos(rng), pos(rng)));
  const Render base = render(W, H, {mesh.draw(clipFromWindow(W, H))});
  for (int sx : {1, 7, 13})
    for (int sy : {0, 3, 17}) {
      glm::dmat4 shifted = clipFromWindow(W, H);
      shifted[3][0] += 2.0 * sx / W;
      shifted[3][1] += 2.0 * sy / H;
      const Render moved = render(W, H, {mesh.draw(shifted)});
      for (int y = 0; y + sy < H; ++y)
        for (int x = 0; x + sx < W; ++x)
          REQUIRE(moved.fb.primitive(x + sx, y + sy) == base.fb.primitive(x, y));
    }
}

TEST_CASE("degenerate input: collinear, zero area after snapping, slivers", "[raster][fill]") {
  const int W = 32, H = 32;
  const glm::dmat4 m = clipFromWindow(W, H);
  Mesh mesh;
  mesh.triangle(sub(100, 100), sub(2000, 2000), sub(5000, 5000));               // collinear
  mesh.triangle(sub(100, 100), sub(100, 100), sub(5000, 300));                  // repeated vertex
  mesh.triangle({3.1f, 3.1f, 0}, {3.1004f, 3.1002f, 0}, {3.1001f, 3.1003f, 0}); // snaps to a point
  mesh.triangle(sub(10 * kSub + 130, 10 * kSub), sub(10 * kSub + 131, 20 * kSub),
                sub(10 * kSub + 130, 30 * kSub)); // one sub-pixel wide, between centres
  const Render r = render(W, H, {mesh.draw(m)});
  REQUIRE(r.stats.pixelsShaded == 0);
  for (uint8_t c : coverage(r.fb))
    REQUIRE(c == 0);
  REQUIRE(r.stats.afterCull < r.stats.afterClip); // the zero-area ones were culled
}
