// Blending (DrawState::blend): GL's source-alpha and additive equations on every channel,
// in draw order, leaving depth and the primitive id to the surface behind; bit-identical
// across ISAs, threads and tiles.
#include <bit>
#include <cmath>

#include <catch2/catch.hpp>

#include "raster/raster_test_util.h"

using namespace rtest;

namespace {

uint8_t channel(uint32_t c, int k) {
  return static_cast<uint8_t>(c >> (8 * k));
}

// The blend in double: what GL's equation gives before rounding to 8 bits.
double blended(Blend blend, double src, double dst, double alpha) {
  const double a = alpha / 255.0;
  return std::min(255.0, src * a + dst * (blend == Blend::Alpha ? 1.0 - a : 1.0));
}

// A window-sized rectangle [x0, x1] x [y0, y1] at depth z.
void rect(Mesh& m, float x0, float y0, float x1, float y1, float z) {
  m.triangle({x0, y0, z}, {x1, y0, z}, {x1, y1, z});
  m.triangle({x0, y0, z}, {x1, y1, z}, {x0, y1, z});
}

} // namespace

TEST_CASE("alpha and additive blending follow GL's equations in draw order, writing neither "
          "depth nor primitive id",
          "[raster][blend]") {
  const int W = 48, H = 40;
  const glm::dmat4 m = clipFromWindow(W, H);
  Mesh opaque, a, b;
  rect(opaque, 0, 0, 24, 40, 0.5f); // the left half: a surface, depth 0.75 in the window
  rect(a, 4, 4, 44, 36, 0.0f);      // two blended layers in front of it, overlapping
  rect(b, 12, 8, 40, 32, 0.2f);
  DrawState so;
  so.color = {0.2f, 0.6f, 1.0f, 1.0f};
  for (Blend mode : {Blend::Alpha, Blend::Additive}) {
    INFO(int(mode));
    DrawState sa, sb;
    sa.blend = sb.blend = mode;
    sa.depthWrite = sb.depthWrite = false;
    sa.color = {0.9f, 0.5f, 0.1f, 0.5f};
    sb.color = {0.3f, 0.8f, 0.6f, 0.25f};
    for (bool swap : {false, true}) {
      std::vector<DrawCall> draws = {opaque.draw(m, so), a.draw(m, sa), b.draw(m, sb)};
      draws[2].primitiveBase = 2;
      draws[1].primitiveBase = 4;
      if (swap)
        std::swap(draws[1], draws[2]);
      Framebuffer fb(W, H);
      fb.clear(packRgba8(40, 80, 120, 200), 1.0f);
      Rasterizer r({.isa = Isa::Scalar, .threads = 1});
      r.draw(fb, draws);
      const uint32_t clearColour = packRgba8(40, 80, 120, 200);
      const uint32_t opaqueColour = packRgba8(51, 153, 255, 255);
      auto packed = [](const glm::vec4& c) {
        return packRgba8(static_cast<uint8_t>(std::floor(c.r * 255.0f + 0.5f)),
                         static_cast<uint8_t>(std::floor(c.g * 255.0f + 0.5f)),
                         static_cast<uint8_t>(std::floor(c.b * 255.0f + 0.5f)),
                         static_cast<uint8_t>(std::floor(c.a * 255.0f + 0.5f)));
      };
      // Expected: the layers in draw order, each rounded to 8 bits as a framebuffer does.
      auto expect = [&](uint32_t under, std::vector<glm::vec4> layers) {
        if (swap && layers.size() == 2)
          std::swap(layers[0], layers[1]);
        uint32_t c = under;
        for (const glm::vec4& l : layers) {
          const uint32_t src = packed(l);
          uint8_t out[4];
          for (int k = 0; k < 4; ++k)
            out[k] = static_cast<uint8_t>(
                std::lround(blended(mode, channel(src, k), channel(c, k), channel(src, 3))));
          c = packRgba8(out[0], out[1], out[2], out[3]);
        }
        return c;
      };
      struct Probe {
        int x, y;
        uint32_t colour;
        uint32_t prim;
        float depth;
      };
      const Probe probes[] = {
          {46, 38, clearColour, kNoPrimitive, 1.0f},                      // nothing
          {2, 2, opaqueColour, 0, 0.75f},                                 // the surface alone
          {6, 6, expect(opaqueColour, {sa.color}), 0, 0.75f},             // a over the surface
          {30, 6, expect(clearColour, {sa.color}), kNoPrimitive, 1},      // a over the clear
          {16, 20, expect(opaqueColour, {sa.color, sb.color}), 0, 0.75f}, // b over a, surface
          {30, 20, expect(clearColour, {sa.color, sb.color}), kNoPrimitive, 1}, // ... the clear
      };
      for (const Probe& p : probes) {
        INFO("pixel " << p.x << ", " << p.y << (swap ? ", b first" : ""));
        const uint32_t got = fb.color(p.x, p.y);
        for (int k = 0; k < 4; ++k)
          REQUIRE(int(channel(got, k)) == int(channel(p.colour, k)));
        REQUIRE(fb.primitive(p.x, p.y) == p.prim);
        REQUIRE(fb.depth(p.x, p.y) == p.depth);
      }
    }
  }
  // Additive saturates; alpha 0 leaves the pixel as it was, alpha 1 replaces it.
  Mesh full;
  rect(full, 0, 0, 48, 40, 0.0f);
  for (const auto& [mode, colour, want] :
       {std::tuple{Blend::Additive, glm::vec4(1, 1, 1, 1), packRgba8(255, 255, 255, 255)},
        std::tuple{Blend::Alpha, glm::vec4(1, 0, 1, 0), packRgba8(40, 80, 120, 200)},
        std::tuple{Blend::Alpha, glm::vec4(0.5f, 0.25f, 0.0f, 1), packRgba8(128, 64, 0, 255)}}) {
    DrawState s;
    s.blend = mode;
    s.color = colour;
    Framebuffer fb(W, H);
    fb.clear(packRgba8(40, 80, 120, 200), 1.0f);
    Rasterizer({.isa = Isa::Scalar, .threads = 1}).draw(fb, std::vector{full.draw(m, s)});
    REQUIRE(fb.color(20, 20) == want);
  }
}

TEST_CASE("blended layers of tiny and large triangles are bit-identical across ISAs, threads "
          "and tiles",
          "[raster][blend][isa]") {
  const int W = 96, H = 72;
  const glm::dmat4 m = clipFromWindow(W, H);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Mesh under, over;
  for (int i = 0; i < 300; ++i) {
    const float cx = W * unit(rng), cy = H * unit(rng);
    const float r = i % 10 == 0 ? 20.0f : 0.5f + 4.0f * unit(rng);
    auto corner = [&](float z) {
      return glm::vec3(cx + r * (2 * unit(rng) - 1), cy + r * (2 * unit(rng) - 1), z);
    };
    under.triangle(corner(0.2f + 0.5f * unit(rng)), corner(0.4f), corner(0.6f));
    over.triangle(corner(-0.5f + unit(rng)), corner(0.0f), corner(0.3f));
  }
  for (size_t i = 0; i < under.positions.size(); ++i)
    under.colors.push_back({unit(rng), unit(rng), unit(rng), 1.0f});
  for (size_t i = 0; i < over.positions.size(); ++i) // particles fade: alpha per vertex
    over.colors.push_back({unit(rng), unit(rng), unit(rng), unit(rng)});
  for (Blend mode : {Blend::Alpha, Blend::Additive}) {
    DrawState su, sv;
    su.shading = sv.shading = Shading::Gouraud;
    sv.blend = mode;
    sv.depthWrite = false;
    std::vector<DrawCall> draws = {under.draw(m, su), over.draw(m, sv)};
    draws[1].primitiveBase = 1000;
    const Render ref = render(W, H, draws, {.isa = Isa::Scalar, .threads = 1, .tileSize = 64});
    // Something was blended over something: the blended layer changed pixels of the opaque.
    const Render base =
        render(W, H, {draws[0]}, {.isa = Isa::Scalar, .threads = 1, .tileSize = 64});
    size_t changed = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        changed += ref.fb.color(x, y) != base.fb.color(x, y);
        REQUIRE(ref.fb.primitive(x, y) == base.fb.primitive(x, y));
        REQUIRE(ref.fb.depth(x, y) == base.fb.depth(x, y));
      }
    REQUIRE(changed > size_t(W * H / 4));
    for (Isa isa : supportedIsas())
      for (int threads : {1, 2})
        for (int tile : {8, 64}) {
          INFO(toString(isa) << ", " << threads << " threads, tile " << tile);
          const Render r = render(W, H, draws, {.isa = isa, .threads = threads, .tileSize = tile});
          size_t diff = 0;
          for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x)
              diff += r.fb.color(x, y) != ref.fb.color(x, y);
          REQUIRE(diff == 0);
        }
  }
}
