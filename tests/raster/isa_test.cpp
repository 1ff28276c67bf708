// Determinism: every SIMD target, thread count and tile size gives the scalar path's
// output bit for bit (TESTING.md, test 11 and "Determinism").
#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <utility>

#include <catch2/catch.hpp>

#include "raster/raster_test_util.h"

using namespace rtest;

namespace {

void requireIdentical(const Framebuffer& a, const Framebuffer& b) {
  size_t diff = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      diff += a.color(x, y) != b.color(x, y) || a.primitive(x, y) != b.primitive(x, y) ||
              std::bit_cast<uint32_t>(a.depth(x, y)) != std::bit_cast<uint32_t>(b.depth(x, y));
  REQUIRE(diff == 0);
}

} // namespace

TEST_CASE("bounding boxes at every offset and size around block and tile edges match scalar",
          "[raster][isa]") {
  const int W = 160, H = 144;
  const glm::dmat4 m = clipFromWindow(W, H);
  Mesh mesh;
  int n = 0;
  // Rectangles (two triangles) and single triangles at every x offset modulo 8 and
  // sizes 0, 1, 7, 8, 9 (block) and 63, 64, 65 (tile), spread over the target.
  for (int size : {0, 1, 7, 8, 9, 63, 64, 65})
    for (int off = 0; off < 8; ++off) {
      const float x0 = static_cast<float>((n * 37) % (W - 70) + off);
      const float y0 = static_cast<float>((n * 53) % (H - 70) + (off * 3) % 8);
      const float s = static_cast<float>(size);
      mesh.triangle({x0, y0, 0.1f}, {x0 + s, y0, 0.2f}, {x0 + s, y0 + s, 0.3f});
      mesh.triangle({x0, y0, 0.1f}, {x0 + s, y0 + s, 0.3f}, {x0, y0 + s, 0.2f});
      mesh.triangle({x0 + 0.3f, y0 + 0.6f, 0.0f}, {x0 + s + 0.6f, y0 + 0.2f, 0.5f},
                    {x0 + 0.5f * s, y0 + s + 0.7f, -0.2f});
      ++n;
    }
  mesh.colors.resize(mesh.positions.size());
  for (size_t i = 0; i < mesh.colors.size(); ++i)
    mesh.colors[i] = glm::vec4((i % 5) / 4.0f, (i % 3) / 2.0f, (i % 7) / 6.0f, 1.0f);
  DrawState s;
  s.shading = Shading::Gouraud;
  s.depthFunc = DepthFunc::LessEqual;
  const Render ref = render(W, H, {mesh.draw(m, s)}, {.isa = Isa::Scalar, .threads = 1});
  REQUIRE(ref.stats.pixelsShaded > 0);
  for (Isa isa : supportedIsas()) {
    INFO(toString(isa));
    const Render r = render(W, H, {mesh.draw(m, s)}, {.isa = isa, .threads = 1});
    requireIdentical(ref.fb, r.fb);
  }
}

TEST_CASE("tiny triangles across block and tile edges, under every depth function and write "
          "mask, match scalar",
          "[raster][isa]") {
  // Triangles of up to 10 pixels (the SIMD targets draw those up to N pixels wide in lane
  // groups laid over their box, the scalar target block by block), three layers deep so the depth
  // test decides, around the 8-pixel blocks and 16-pixel tiles; and long slivers whose
  // box on the target is small only because the target clamps it.
  const int W = 72, H = 56;
  const glm::dmat4 m = clipFromWindow(W, H);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Mesh mesh;
  for (int layer = 0; layer < 3; ++layer)
    for (int i = 0; i < 900; ++i) {
      const float cx = 14.0f + 48.0f * unit(rng), cy = 12.0f + 36.0f * unit(rng);
      const float r = 0.3f + (i % 3 == 0 ? 4.5f : 2.2f) * unit(rng);
      auto corner = [&] {
        return glm::vec3(cx + r * (2 * unit(rng) - 1), cy + r * (2 * unit(rng) - 1),
                         0.3f * layer + 0.2f * unit(rng) - 0.5f);
      };
      mesh.triangle(corner(), corner(), corner());
    }
  mesh.triangle({-400.0f, 1.5f, 0.0f}, {2.5f, 0.2f, 0.0f}, {2.0f, 2.8f, 0.0f});
  mesh.triangle({W - 1.5f, H - 2.5f, 0.1f}, {W + 600.0f, H - 1.0f, 0.1f},
                {W - 0.2f, H + 500.0f, 0.1f});
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    mesh.colors.push_back({unit(rng), unit(rng), unit(rng), 1.0f});
    mesh.normals.push_back(glm::normalize(glm::vec3(unit(rng) - 0.5f, unit(rng) - 0.5f, 1.0f)));
  }
  // Seven depth-function and write-mask cases (DrawState's defaults: Less, test and both
  // writes on).
  const DrawState cases[] = {
      {.shading = Shading::Lambert},
      {.depthFunc = DepthFunc::LessEqual, .shading = Shading::Gouraud},
      {.depthWrite = false, .shading = Shading::Lambert},
      {.depthFunc = DepthFunc::Always, .shading = Shading::Flat},
      {.depthFunc = DepthFunc::NotEqual, .depthWrite = false, .shading = Shading::Gouraud},
      {.depthTest = false, .shading = Shading::Lambert},
      {.colorWrite = false, .shading = Shading::Lambert}};
  for (const DrawState& s : cases) {
    const Render ref =
        render(W, H, {mesh.draw(m, s)}, {.isa = Isa::Scalar, .threads = 1, .tileSize = 16});
    REQUIRE(ref.stats.pixelsShaded > 1000);
    for (Isa isa : supportedIsas())
      for (int tile : {8, 16, 64}) {
        INFO(toString(isa) << ", tile " << tile << ", depth function " << int(s.depthFunc));
        const Render r =
            render(W, H, {mesh.draw(m, s)}, {.isa = isa, .threads = 2, .tileSize = tile});
        requireIdentical(ref.fb, r.fb);
        REQUIRE(r.stats.pixelsShaded == ref.stats.pixelsShaded);
      }
  }
}

TEST_CASE("NotEqual against a depth buffer cleared to NaN passes on every ISA, as C++'s !=",
          "[raster][isa]") {
  // Highway's Ne is ordered on AVX2 and AVX-512 (NaN compares not-unequal) and unordered on SSE4
  // and the scalar target; the depth test is !(z == stored) on all of them.
  const int W = 48, H = 40;
  const glm::dmat4 m = clipFromWindow(W, H);
  Mesh mesh;
  mesh.triangle({2.0f, 2.0f, 0.1f}, {30.0f, 4.0f, 0.2f}, {10.0f, 35.0f, 0.3f}); // block path
  for (int i = 0; i < 12; ++i) {                                                // small path
    const float x = 32.0f + float(i % 3) * 4.5f, y = 3.0f + float(i / 3) * 9.0f;
    mesh.triangle({x, y, 0.2f}, {x + 3.2f, y + 0.4f, 0.3f}, {x + 1.1f, y + 3.7f, 0.1f});
  }
  const DrawState s{.depthFunc = DepthFunc::NotEqual, .shading = Shading::Flat};
  auto draw = [&](Isa isa) {
    Render r{Framebuffer(W, H), {}};
    r.fb.clear(packRgba8(0, 0, 0, 255), std::numeric_limits<float>::quiet_NaN());
    Rasterizer rasterizer({.isa = isa, .threads = 1});
    const std::vector<DrawCall> draws{mesh.draw(m, s)};
    r.stats = rasterizer.draw(r.fb, draws);
    return r;
  };
  const Render ref = draw(Isa::Scalar);
  size_t covered = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      covered += ref.fb.primitive(x, y) != kNoPrimitive;
  REQUIRE(covered > 300);
  REQUIRE(ref.stats.pixelsShaded == covered); // every covered pixel passed
  for (Isa isa : supportedIsas()) {
    INFO(toString(isa));
    const Render r = draw(isa);
    requireIdentical(ref.fb, r.fb);
    REQUIRE(r.stats.pixelsShaded == ref.stats.pixelsShaded);
  }
}

TEST_CASE("a full scene is bit-identical across ISAs, thread counts and tile sizes",
          "[raster][isa]") {
  const int W = 200, H = 152;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> p(-1.2f, 1.2f), unit(0.0f, 1.0f);
  // Triangles in a perspective frustum, some crossing the near plane.
  Mesh mesh;
  for (int i = 0; i < 3000; ++i) {
    const glm::vec3 c(p(rng), p(rng), -1.0f - 4.0f * unit(rng));
    const float r = i % 50 == 0 ? 3.0f : 0.15f;
    mesh.triangle(c + r * glm::vec3(p(rng), p(rng), p(rng)),
                  c + r * glm::vec3(p(rng), p(rng), p(rng)),
                  c + r * glm::vec3(p(rng), p(rng), p(rng)));
  }
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    mesh.colors.push_back({unit(rng), unit(rng), unit(rng), 1.0f});
    mesh.normals.push_back(glm::normalize(glm::vec3(p(rng), p(rng), 1.0f)));
    mesh.uvs.push_back({2.0f * p(rng), 2.0f * p(rng)});
  }
  glm::dmat4 P(0.0); // glFrustum(-0.5, 0.5, -0.4, 0.4, 0.5, 6)
  const double n = 0.5, f = 6.0;
  P[0][0] = 2 * n / 1.0;
  P[1][1] = 2 * n / 0.8;
  P[2][2] = -(f + n) / (f - n);
  P[2][3] = -1;
  P[3][2] = -2 * f * n / (f - n);
  std::vector<uint32_t> texels(64 * 32);
  for (uint32_t& t : texels)
    t = static_cast<uint32_t>(rng()) | 0xFF000000u;
  const Texture tex = Texture::fromRgba8(64, 32, texels, true);

  std::vector<DrawCall> draws;
  const Shading shadings[] = {Shading::Flat, Shading::Gouraud, Shading::Lambert, Shading::Textured};
  const size_t perDraw = mesh.indices.size() / 4 / 3 * 3;
  for (int k = 0; k < 4; ++k) {
    DrawCall d = mesh.draw(P);
    d.indices = std::span(mesh.indices).subspan(k * perDraw, perDraw);
    d.state.depthTest = true;
    d.state.shading = shadings[k];
    d.state.texture = &tex;
    d.state.lightDirection = glm::vec3(0.3f, 0.5f, 0.8f);
    d.state.cullBackFaces = k == 2;
    d.clipPlanes[0] = glm::dvec4(1.0, 0.2, 0.0, 0.3);
    d.clipPlaneMask = k % 2 ? 1u : 0u;
    d.primitiveBase = static_cast<uint32_t>(k * perDraw / 3);
    draws.push_back(d);
  }
  const Render ref = render(W, H, draws, {.isa = Isa::Scalar, .threads = 1, .tileSize = 64});
  REQUIRE(ref.stats.pixelsShaded > static_cast<uint64_t>(W * H));
  REQUIRE(ref.stats.clipped > 0);
  for (Isa isa : supportedIsas())
    for (int threads : {1, 2, 3})
      for (int tile : {0, 8, 64, 128}) { // 0: chosen per frame
        INFO(toString(isa) << ", " << threads << " threads, tile " << tile);
        const Render r = render(W, H, draws, {.isa = isa, .threads = threads, .tileSize = tile});
        requireIdentical(ref.fb, r.fb);
        REQUIRE(r.stats.pixelsShaded == ref.stats.pixelsShaded);
        REQUIRE(r.stats.tileSize == (tile != 0 ? tile : autoTileSize(W, H, threads)));
        // Cleared by the draw, tile by tile, over a framebuffer full of something else.
        Framebuffer dirty(W, H);
        dirty.clear(packRgba8(9, 9, 9, 9), 0.125f);
        for (size_t k = 0; k < static_cast<size_t>(W + 7) / 8 * 8 * 3; ++k)
          dirty.primData()[k] = 7u;
        Rasterizer rz({.isa = isa, .threads = threads, .tileSize = tile});
        rz.draw(dirty, draws, ClearValues{});
        requireIdentical(ref.fb, dirty);
        // The next frame shares setup out by the first one's chunk times (cutsByTime): other
        // chunks, the same pixels.
        if (threads > 1) {
          rz.draw(dirty, draws, ClearValues{});
          requireIdentical(ref.fb, dirty);
        }
      }
}

TEST_CASE("vertices shared out where setup's shares start: the same pixels from draws of any "
          "shape at any thread count",
          "[raster][isa]") {
  // The vertex stage cuts each thread's vertices where its share of setup starts using them
  // (pipeline.cpp, vertexCut): draws with nothing, with vertices but no triangles, with their
  // vertices in the reverse of the order their triangles use them, and tiny ones, between the
  // shares' starts, every vertex still transformed once.
  const int W = 96, H = 80;
  const glm::dmat4 m = clipFromWindow(W, H);
  Mesh mesh;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> x(0.0f, float(W)), y(0.0f, float(H)), z(0.0f, 1.0f);
  for (int i = 0; i < 5000; ++i) {
    const glm::vec3 c(x(rng), y(rng), z(rng));
    mesh.triangle(c, c + glm::vec3(4.0f, 0.5f, 0.1f), c + glm::vec3(1.0f, 3.5f, -0.1f));
  }
  mesh.colors.resize(mesh.positions.size());
  for (size_t i = 0; i < mesh.colors.size(); ++i)
    mesh.colors[i] = glm::vec4((i % 5) / 4.0f, (i % 3) / 2.0f, (i % 7) / 6.0f, 1.0f);
  DrawState s;
  s.shading = Shading::Gouraud;
  Mesh reversed = mesh; // vertex i is the mesh's n - 1 - i
  std::reverse(reversed.positions.begin(), reversed.positions.end());
  std::reverse(reversed.colors.begin(), reversed.colors.end());
  for (uint32_t& i : reversed.indices)
    i = static_cast<uint32_t>(mesh.positions.size()) - 1 - i;
  const size_t half = mesh.indices.size() / 2 / 3 * 3;
  std::vector<DrawCall> draws(8, mesh.draw(m, s));
  draws[0] = DrawCall{};                                // nothing at all
  draws[1].indices = draws[1].indices.subspan(0, half); // the first half of the triangles
  draws[2].indices = {};                                // vertices, no triangles
  draws[3] = reversed.draw(m, s);
  draws[4] = DrawCall{};
  draws[5].indices = draws[5].indices.subspan(0, 30); // ten triangles
  draws[6].indices = draws[6].indices.subspan(half);  // the second half
  // 4,989 triangles: 15,000 in all, so that the first frame's cut by count at 2 and 4 threads
  // falls at 7,500, where draw 5 starts (after the empty draw 4).
  draws[7].indices = draws[7].indices.subspan(3 * 11, 3 * 4989);
  for (size_t k = 0; k < draws.size(); ++k)
    draws[k].primitiveBase = static_cast<uint32_t>(k * 10000);
  const Render ref = render(W, H, draws, {.isa = Isa::Scalar, .threads = 1, .tileSize = 32});
  REQUIRE(ref.stats.pixelsShaded > static_cast<uint64_t>(W * H));
  for (int threads : {2, 3, 4}) {
    INFO(threads << " threads");
    Framebuffer fb(W, H);
    Rasterizer rz({.isa = bestIsa(), .threads = threads, .tileSize = 32});
    for (int frame = 0; frame < 3; ++frame) { // the first by counts, the next by chunk times
      fb.clear();
      const FrameStats st = rz.draw(fb, draws);
      requireIdentical(ref.fb, fb);
      REQUIRE(st.pixelsShaded == ref.stats.pixelsShaded);
    }
  }
  // Fewer triangles than threads: the vertex chunks shared out by count.
  // Three triangles, the first, the middle and the last, whose vertices lie in three of the
  // draw's four vertex chunks, after a draw with vertices and no triangles.
  std::vector<uint32_t> three;
  for (size_t t : {size_t(0), size_t(2500), size_t(4999)})
    three.insert(three.end(), &mesh.indices[3 * t], &mesh.indices[3 * t + 3]);
  std::vector<DrawCall> few = {draws[2], draws[5]};
  few[1].indices = three;
  const Render fewRef = render(W, H, few, {.isa = Isa::Scalar, .threads = 1, .tileSize = 32});
  REQUIRE(fewRef.stats.pixelsShaded > 0);
  requireIdentical(fewRef.fb,
                   render(W, H, few, {.isa = bestIsa(), .threads = 4, .tileSize = 32}).fb);
  // An index out of range among the triangles that place a share's start (at 3 threads the third
  // share starts at triangle 10,000, draw 6's 2,490th) is still the clipper's error.
  std::vector<uint32_t> bad(draws[6].indices.begin(), draws[6].indices.end());
  bad[3 * 2480 + 1] = static_cast<uint32_t>(mesh.positions.size());
  std::vector<DrawCall> badDraws = draws;
  badDraws[6].indices = bad;
  for (int threads : {1, 2, 3}) {
    INFO(threads << " threads");
    Framebuffer fb(W, H);
    REQUIRE_THROWS_WITH(Rasterizer({.isa = bestIsa(), .threads = threads}).draw(fb, badDraws),
                        "draw call 6: index 15000 is out of range (15000 vertices)");
  }
}

TEST_CASE("profiling a frame changes no pixel and counts the tasks the frame has",
          "[raster][isa]") {
  const int W = 200, H = 152;
  Mesh mesh;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> p(-1.0f, 1.0f);
  for (int i = 0; i < 9000; ++i) { // 3 chunks of 4096 triangles
    const glm::vec3 c(p(rng), p(rng), -0.5f * p(rng));
    mesh.triangle(c, c + glm::vec3(0.05f, 0.0f, 0.0f), c + glm::vec3(0.0f, 0.05f, 0.0f));
  }
  const std::vector<DrawCall> draws = {mesh.draw(glm::dmat4(1.0))};
  for (int threads : {1, 2}) {
    INFO(threads << " threads");
    const Render plain = render(W, H, draws, {.threads = threads, .tileSize = 64});
    const Render profiled =
        render(W, H, draws, {.threads = threads, .tileSize = 64, .profile = true});
    requireIdentical(plain.fb, profiled.fb);
    for (const StageProfile& sp : plain.stats.profile)
      CHECK(sp.tasks == 0); // nothing timed inside without the option
    const StageProfile* st = profiled.stats.profile.data();
    // 27,000 vertices in chunks of 4096; on two threads, cut too where the second share of setup
    // (below) starts using them: at vertex 13,500, each triangle using three of its own.
    CHECK(st[0].tasks == (threads == 1 ? 7 : 8));
    // 9,000 triangles in chunks of 4096 on one thread; on two, two shares of 4,500, each in
    // chunks of half the triangles it has left: 2,250, 1,125, 562 and the last 563.
    CHECK(st[1].tasks == (threads == 1 ? 3 : 8));
    CHECK(st[2].tasks == 4 * 3); // 64-pixel tiles over 200 x 152
    for (size_t k = 0; k < 3; ++k) {
      CHECK(st[k].taskMaxMs <= st[k].taskSumMs);
      CHECK(st[k].taskSumMs > 0);
      CHECK(st[k].serialMs >= 0);
    }
  }
}

TEST_CASE("the tile size chosen per frame: 128 pixels while that leaves 16 tiles a thread",
          "[raster][isa]") {
  // 1024 x 768: 48 tiles of 128 pixels, 192 of 64.
  REQUIRE(autoTileSize(1024, 768, 1) == 128);
  REQUIRE(autoTileSize(1024, 768, 3) == 128);
  REQUIRE(autoTileSize(1024, 768, 4) == 64);
  REQUIRE(autoTileSize(1920, 1080, 8) == 128); // 15 x 9 = 135 tiles
  REQUIRE(autoTileSize(1920, 1080, 9) == 64);
  REQUIRE(autoTileSize(64, 64, 1) == 64);
  REQUIRE(autoTileSize(1024, 768, 0) == 128); // as one thread
}

TEST_CASE("an ISA the CPU lacks, and bad options, are refused", "[raster][isa]") {
  REQUIRE_THROWS_AS(Rasterizer({.isa = Isa::Scalar, .threads = -1}), std::invalid_argument);
  for (int tile : {-8, 4, 12, 264})
    REQUIRE_THROWS_AS(Rasterizer({.isa = Isa::Scalar, .threads = 1, .tileSize = tile}),
                      std::invalid_argument);
  REQUIRE(parseIsa("best") == bestIsa());
  REQUIRE(parseIsa("avx2") == Isa::Avx2);
  REQUIRE_FALSE(parseIsa("neon"));
  REQUIRE_THROWS_AS(Framebuffer(kMaxTargetSize + 1, 16), std::invalid_argument);
  for (Isa isa : {Isa::Sse4, Isa::Avx2, Isa::Avx512})
    if (!isaSupported(isa))
      REQUIRE_THROWS_AS(Rasterizer({.isa = isa}), std::invalid_argument);
}

TEST_CASE("malformed draw calls are refused before anything is drawn", "[raster][isa]") {
  const int W = 32, H = 32;
  Mesh good;
  good.triangle({2, 2, 0}, {30, 2, 0}, {2, 30, 0});
  Mesh bad = good;
  for (int i = 0; i < 5000; ++i) // the bad index far into the list, in a later chunk
    bad.triangle({2, 2, 0}, {30, 2, 0}, {2, 30, 0});
  bad.indices[3 * 4500 + 1] = static_cast<uint32_t>(bad.positions.size());
  Framebuffer fb(W, H);
  Rasterizer r({.isa = bestIsa(), .threads = 2});
  const std::vector<DrawCall> draws = {good.draw(clipFromWindow(W, H)),
                                       bad.draw(clipFromWindow(W, H))};
  REQUIRE_THROWS_AS(r.draw(fb, draws), std::invalid_argument);
  for (uint8_t c : coverage(fb))
    REQUIRE(c == 0); // not even the good draw was drawn
  DrawCall textured = good.draw(clipFromWindow(W, H));
  textured.state.shading = Shading::Textured; // no texture, no coordinates
  REQUIRE_THROWS_AS(r.draw(fb, std::span(&textured, 1)), std::invalid_argument);
}

TEST_CASE("a clear skips only blocks still clean from the last one: frames that move, clear to "
          "other values, draw without a clear or follow writes from outside match full clears",
          "[raster]") {
  // Small triangles in the bottom-left corner of the target, or in the top-right one, so that
  // the tiles drawn in one frame are empty in the next and the other way round. The target
  // `got` keeps its clean blocks from frame to frame; `want` is made to forget them before every
  // frame (its non-const accessor), so every clear writes all of it, as before clean blocks.
  const int W = 200, H = 150;
  const glm::dmat4 m = clipFromWindow(W, H);
  auto meshAt = [](float x0, float y0) {
    Mesh mesh;
    for (int i = 0; i < 40; ++i) {
      const float x = x0 + float(i % 8) * 4.0f, y = y0 + float(i / 8) * 4.0f;
      mesh.triangle({x, y, 0.1f}, {x + 3.5f, y + 0.5f, 0.2f}, {x + 1.0f, y + 3.0f, 0.3f});
    }
    return mesh;
  };
  const Mesh low = meshAt(3.0f, 2.0f), high = meshAt(160.0f, 125.0f);
  const DrawState state{.shading = Shading::Flat, .color = {0.2f, 0.6f, 0.9f, 1.0f}};
  // b to c changes the depth alone, c to e the colour alone.
  const ClearValues a{packRgba8(10, 20, 30, 255), 1.0f}, b{packRgba8(40, 50, 60, 255), 0.75f},
      c{packRgba8(40, 50, 60, 255), 1.0f}, e{packRgba8(70, 80, 90, 255), 1.0f};
  enum Poke { None, Colour, Depth, Id }; // a pixel of an empty tile written from outside first
  struct Step {
    const Mesh* mesh;         // null: no draw call
    const ClearValues* clear; // null: drawn over what is there
    Poke poke;
    bool skips; // whether the clear may skip blocks
  };
  const Step steps[] = {
      {&low, &a, None, false},      {&low, &a, None, true},   {&high, &a, None, true},
      {&high, &a, None, true},      {&high, &b, None, false}, {&high, &b, Colour, false},
      {&low, nullptr, None, false}, {&low, &b, None, true},   {&high, &b, None, true},
      {&high, &c, None, false},     {&high, &e, None, false}, {&high, &e, Depth, false},
      {&high, &e, None, true},      {&high, &e, Id, false},   {nullptr, &e, None, true},
      {&low, &e, None, true}};
  for (Isa isa : {Isa::Scalar, bestIsa()})
    for (int threads : {1, 3}) {
      Rasterizer r16({.isa = isa, .threads = threads, .tileSize = 16});
      Rasterizer rAuto({.isa = isa, .threads = threads});
      Framebuffer got(W, H), want(W, H);
      const uint64_t blocks = uint64_t(got.blocksX()) * got.blocksY();
      const size_t pixels = blocks * kBlockPixels; // the padding beyond the edge included
      for (size_t i = 0; i < std::size(steps); ++i) {
        const Step& st = steps[i];
        CAPTURE(toString(isa), threads, i);
        for (Framebuffer* f : {&got, &want}) {
          const size_t at = f->index(W - 1, 0);
          if (st.poke == Colour)
            f->colorData()[at] = 0x12345678u;
          if (st.poke == Depth)
            f->depthData()[at] = 0.125f;
          if (st.poke == Id)
            f->primData()[at] = 77u;
        }
        (void)want.colorData();              // forgets its clean blocks
        Rasterizer& r = i % 2 ? r16 : rAuto; // two tile sizes on one target
        std::vector<DrawCall> d;
        if (st.mesh)
          d.push_back(st.mesh->draw(m, state));
        FrameStats g, w;
        if (st.clear) {
          g = r.draw(got, d, *st.clear);
          w = r.draw(want, d, *st.clear);
          REQUIRE(w.blocksCleared == blocks);
          if (st.skips)
            REQUIRE(g.blocksCleared < blocks / 2); // most of the target stays clean
          else
            REQUIRE(g.blocksCleared == blocks);
        } else {
          g = r.draw(got, d);
          w = r.draw(want, d);
          REQUIRE(g.blocksCleared == 0);
        }
        REQUIRE(g.pixelsShaded == w.pixelsShaded);
        if (st.mesh)
          REQUIRE(g.pixelsShaded > 100);
        else
          REQUIRE(g.pixelsShaded == 0);
        const Framebuffer &gc = got, &wc = want;
        REQUIRE(std::equal(gc.colorData(), gc.colorData() + pixels, wc.colorData()));
        REQUIRE(std::memcmp(gc.depthData(), wc.depthData(), pixels * sizeof(float)) == 0);
        REQUIRE(std::equal(gc.primData(), gc.primData() + pixels, wc.primData()));
      }
      // Framebuffer::clear and Rasterizer::clear leave every block clean to their values.
      got.clear(a.rgba, a.depth);
      const DrawCall d = low.draw(m, state);
      REQUIRE(rAuto.draw(got, std::span<const DrawCall>(&d, 1), a).blocksCleared < blocks / 2);
      rAuto.clear(got, b.rgba, b.depth);
      REQUIRE(rAuto.draw(got, std::span<const DrawCall>(&d, 1), b).blocksCleared < blocks / 2);
      REQUIRE(rAuto.draw(got, std::span<const DrawCall>(&d, 1), a).blocksCleared == blocks);
    }
}

TEST_CASE("Rasterizer::clear and a draw that clears equal Framebuffer::clear for any thread count",
          "[raster]") {
  for (int threads : {1, 2, 3})
    for (auto [w, h] : {std::pair{1, 1}, {13, 7}, {640, 480}, {1023, 769}}) {
      raster::Framebuffer a(w, h), b(w, h), c(w, h);
      // Something drawn first, so that the clear has work to do.
      for (raster::Framebuffer* f : {&a, &b, &c}) {
        const size_t n = static_cast<size_t>(f->blocksX()) * f->blocksY() * raster::kBlockPixels;
        std::fill_n(f->colorData(), n, 7u);
        std::fill_n(f->depthData(), n, 0.5f);
        std::fill_n(f->primData(), n, 3u);
      }
      a.clear(raster::packRgba8(1, 2, 3, 4), 0.25f);
      raster::Rasterizer r({.isa = raster::Isa::Scalar, .threads = threads});
      r.clear(b, raster::packRgba8(1, 2, 3, 4), 0.25f);
      // And the clear a draw does tile by tile, padding blocks included, for every tile size.
      for (int tile : {8, 64, 256}) {
        raster::Rasterizer rt({.isa = raster::Isa::Scalar, .threads = threads, .tileSize = tile});
        rt.draw(c, {}, raster::ClearValues{raster::packRgba8(1, 2, 3, 4), 0.25f});
        const size_t n = static_cast<size_t>(a.blocksX()) * a.blocksY() * raster::kBlockPixels;
        CHECK(std::equal(a.colorData(), a.colorData() + n, c.colorData()));
        CHECK(std::equal(a.depthData(), a.depthData() + n, c.depthData()));
        CHECK(std::equal(a.primData(), a.primData() + n, c.primData()));
        std::fill_n(c.colorData(), n, 7u);
      }
      const size_t n = static_cast<size_t>(a.blocksX()) * a.blocksY() * raster::kBlockPixels;
      CHECK(std::equal(a.colorData(), a.colorData() + n, b.colorData()));
      CHECK(std::equal(a.depthData(), a.depthData() + n, b.depthData()));
      CHECK(std::equal(a.primData(), a.primData() + n, b.primData()));
    }
}
