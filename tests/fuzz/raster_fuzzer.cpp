// libFuzzer target for the rasteriser's draw calls. Three shapes of input, chosen by the
// first byte:
//  - grid: triangles with vertices on the sub-pixel grid of a small viewport, each drawn
//    alone and compared pixel by pixel with the int64 reference (tests/raster);
//  - fan: a fan of triangles around a point of the viewport whose outer vertices lie far
//    outside it (up to 3e4 viewports away), each vertex at its own w in [2^-20, 2^20]:
//    the fan covers the viewport, so every pixel must be covered exactly once;
//  - raw: any floats as positions and matrix (NaN, infinities, 1e38, w <= 0), drawn twice,
//    the second time blended or not: no crash, no NaN or infinity in the depth buffer.
// Every input is drawn on a SIMD target, thread count and tile size taken from the input,
// and must give the same framebuffer, bit for bit, as the scalar target on one thread.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <vector>

#include <raster/isa.h>
#include <raster/pipeline.h>

#include "raster/raster_test_util.h"

namespace {

using namespace raster;

constexpr int kWidth = 41, kHeight = 23;

// Reads the input a few bytes at a time; zeros once it runs out.
class Bytes {
public:
  Bytes(const uint8_t* d, size_t n) : d_(d), n_(n) {}
  uint32_t u32() {
    uint32_t v = 0;
    for (int k = 0; k < 4; ++k)
      v = (v << 8) | (i_ < n_ ? d_[i_++] : 0u);
    return v;
  }
  uint8_t u8() { return i_ < n_ ? d_[i_++] : 0; }
  float f32() {
    const uint32_t v = u32();
    float f;
    std::memcpy(&f, &v, 4);
    return f;
  }
  double unit() { return u32() / 4294967296.0; } // [0, 1)
  bool more() const { return i_ < n_; }

private:
  const uint8_t* d_;
  size_t n_, i_ = 0;
};

struct Options {
  RasterOptions raster;
  bool depthTest = false;
};

Options optionsFrom(Bytes& in) {
  const std::vector<Isa> isas = supportedIsas();
  Options o;
  o.raster.isa = isas[in.u8() % isas.size()];
  o.raster.threads = 1 + in.u8() % 3;
  constexpr int kTiles[] = {8, 16, 24, 64};
  o.raster.tileSize = kTiles[in.u8() % 4];
  o.depthTest = in.u8() & 1;
  return o;
}

Framebuffer draw(const std::vector<DrawCall>& draws, const RasterOptions& options) {
  Framebuffer fb(kWidth, kHeight);
  Rasterizer r(options);
  r.draw(fb, draws, ClearValues{});
  return fb;
}

// The framebuffer as drawn by the chosen options, checked against the scalar path.
Framebuffer drawChecked(const std::vector<DrawCall>& draws, const Options& o) {
  const Framebuffer a = draw(draws, o.raster);
  const Framebuffer b = draw(draws, {.isa = Isa::Scalar, .threads = 1, .tileSize = 64});
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const float da = a.depth(x, y), db = b.depth(x, y);
      if (a.color(x, y) != b.color(x, y) || a.primitive(x, y) != b.primitive(x, y) ||
          std::memcmp(&da, &db, 4) != 0)
        std::abort(); // not bit-identical across targets, threads or tiles
      if (!std::isfinite(da) || da < 0.0f || da > 1.0f)
        std::abort(); // a depth outside [0, 1] written
    }
  return a;
}

DrawState stateFor(const Options& o) {
  DrawState s;
  s.depthTest = o.depthTest;
  s.depthFunc = DepthFunc::LessEqual;
  return s;
}

void gridCase(Bytes& in, const Options& o) {
  const glm::dmat4 clipFromWindow = rtest::clipFromWindow(kWidth, kHeight);
  while (in.more()) {
    rtest::RefTriangle t{};
    rtest::Mesh m;
    glm::vec3 v[3];
    for (int k = 0; k < 3; ++k) {
      // Sub-pixel positions within the viewport and a margin of 4 pixels.
      t.x[k] = static_cast<int64_t>(in.u32() % ((kWidth + 8) * rtest::kSub)) - 4 * rtest::kSub;
      t.y[k] = static_cast<int64_t>(in.u32() % ((kHeight + 8) * rtest::kSub)) - 4 * rtest::kSub;
      v[k] = rtest::sub(t.x[k], t.y[k], 0.0f);
    }
    m.triangle(v[0], v[1], v[2]);
    const Framebuffer fb = drawChecked({m.draw(clipFromWindow, stateFor(o))}, o);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x)
        if ((fb.primitive(x, y) != kNoPrimitive) != rtest::refCovers(t, x, y))
          std::abort(); // differs from the int64 reference
  }
}

void fanCase(Bytes& in, const Options& o) {
  // The centre inside the viewport (NDC), n >= 6 outer vertices at increasing angles,
  // jittered by under half their spacing (gaps under 120 degrees), at radius >= 6 NDC:
  // every edge of the fan's polygon is 3 NDC or more from the centre, so it holds the
  // viewport.
  const int n = 6 + in.u8() % 6;
  const double cx = 1.8 * in.unit() - 0.9, cy = 1.8 * in.unit() - 0.9;
  std::vector<double> angles;
  double a = 2.0 * std::numbers::pi * in.unit();
  const double gap = 2.0 * std::numbers::pi / n;
  for (int k = 0; k < n; ++k, a += gap)
    angles.push_back(a + 0.9 * gap * (in.unit() - 0.5) * (k + 1 < n ? 1.0 : 0.0));
  // clip = (x, y, 0, z): a vertex (x w, y w, w) lands at NDC (x, y) with w its own.
  glm::dmat4 clipFromObject(0.0);
  clipFromObject[0][0] = 1.0;
  clipFromObject[1][1] = 1.0;
  clipFromObject[2][3] = 1.0;
  auto vertex = [&](double x, double y) {
    const double w = std::ldexp(1.0 + in.unit(), static_cast<int>(in.u8() % 41) - 20);
    return glm::vec3(static_cast<float>(x * w), static_cast<float>(y * w), static_cast<float>(w));
  };
  std::vector<glm::vec3> outer;
  for (double angle : angles) {
    const double r = 6.0 + 3e4 * std::pow(in.unit(), 4.0);
    outer.push_back(vertex(cx + r * std::cos(angle), cy + r * std::sin(angle)));
  }
  const glm::vec3 centre = vertex(cx, cy);
  std::vector<int> count(kWidth * kHeight, 0);
  for (int k = 0; k < n; ++k) {
    rtest::Mesh m;
    m.triangle(centre, outer[k], outer[(k + 1) % n]);
    const Framebuffer fb = drawChecked({m.draw(clipFromObject, stateFor(o))}, o);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x)
        count[y * kWidth + x] += fb.primitive(x, y) != kNoPrimitive;
  }
  for (int c : count)
    if (c != 1)
      std::abort(); // a pixel covered twice or not at all
}

void rawCase(Bytes& in, const Options& o) {
  glm::dmat4 clipFromObject;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      clipFromObject[c][r] = in.f32();
  // The same triangles drawn a second time, blended over the first (or not).
  const Blend blend = static_cast<Blend>(in.u8() % 3);
  const glm::vec4 colour(in.unit(), in.unit(), in.unit(), in.unit());
  rtest::Mesh m;
  while (in.more() && m.positions.size() < 3 * 64) {
    glm::vec3 v[3];
    for (auto& p : v)
      p = glm::vec3(in.f32(), in.f32(), in.f32());
    m.triangle(v[0], v[1], v[2]);
  }
  DrawCall d = m.draw(clipFromObject, stateFor(o));
  d.clipPlaneMask = in.u8();
  for (auto& plane : d.clipPlanes)
    plane = glm::dvec4(in.f32(), in.f32(), in.f32(), in.f32());
  DrawCall over = d;
  over.state.blend = blend;
  over.state.color = colour;
  over.state.depthWrite = blend == Blend::None;
  drawChecked({d, over}, o);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  const uint8_t shape = in.u8();
  const Options o = optionsFrom(in);
  switch (shape % 3) {
  case 0:
    gridCase(in, o);
    break;
  case 1:
    fanCase(in, o);
    break;
  default:
    rawCase(in, o);
    break;
  }
  return 0;
}
