#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <reference/compare.h>

namespace reference {

bool Comparison::colorOk() const {
  // OpenImageIO idiff style: at most 1 % of the pixels above 1/255, none above 2/255.
  return colorOver2 == 0 &&
         static_cast<double>(colorOver1) <= 0.01 * static_cast<double>(colorCompared);
}

bool Comparison::texturedOk() const {
  return static_cast<double>(texturedOver8) <=
         kTexturedShareOver8 * static_cast<double>(texturedCompared);
}

namespace {

int colorError(uint32_t a, uint32_t b) {
  int m = 0;
  for (int k = 0; k < 4; ++k)
    m = std::max(m, std::abs(int((a >> (8 * k)) & 0xFF) - int((b >> (8 * k)) & 0xFF)));
  return m;
}

enum class Verdict { Agree, Partial, Coverage, Depth, Color, TexturedOver8 };

struct PixelResult {
  Verdict verdict = Verdict::Agree;
  bool textured = false;
  int colorErr = 0;
  double depthErr = 0.0, bound = 0.0;
};

PixelResult judge(const scene::FrameSpec& f, const Coverage& cov, const Image& a, const Image& b,
                  size_t i, int snapping) {
  PixelResult r;
  const PixelClass c = cov.cls[i];
  if (c == PixelClass::Partial) {
    r.verdict = Verdict::Partial;
    return r;
  }
  const uint32_t want = c == PixelClass::Full ? cov.prim[i] : raster::kNoPrimitive;
  if (a.prim[i] != want || b.prim[i] != want) {
    r.verdict = Verdict::Coverage;
    return r;
  }
  if (c == PixelClass::Full) {
    r.depthErr = std::abs(double(a.depth[i]) - double(b.depth[i]));
    r.bound = depthBound(cov.depthSlope[i], snapping);
    const scene::FrameItem* it = f.itemOf(want);
    r.textured = it && it->shading == raster::Shading::Textured;
  }
  r.colorErr = colorError(a.color[i], b.color[i]);
  if (r.depthErr > r.bound)
    r.verdict = Verdict::Depth;
  else if (r.textured && r.colorErr > 8)
    r.verdict = Verdict::TexturedOver8;
  else if (!r.textured && r.colorErr > 2)
    r.verdict = Verdict::Color;
  return r;
}

} // namespace

Comparison compare(const scene::FrameSpec& f, const Coverage& cov, const Image& ours,
                   const Image& oracle, int snapping) {
  Comparison cmp;
  cmp.oracle = oracle.renderer;
  cmp.pixels = cov.cls.size();
  double texturedSum = 0.0;
  for (int y = 0; y < cov.height; ++y)
    for (int x = 0; x < cov.width; ++x) {
      const size_t i = static_cast<size_t>(y) * cov.width + x;
      const PixelClass c = cov.cls[i];
      cmp.full += c == PixelClass::Full;
      cmp.none += c == PixelClass::None;
      cmp.partial += c == PixelClass::Partial;
      const PixelResult r = judge(f, cov, ours, oracle, i, snapping);
      if (r.verdict == Verdict::Partial)
        continue;
      if (r.verdict == Verdict::Coverage) {
        (c == PixelClass::Full ? cmp.fullMismatches : cmp.noneMismatches)++;
        if (cmp.mismatches.size() < kMaxListed)
          cmp.mismatches.push_back({x, y, c, cov.prim[i], ours.prim[i], oracle.prim[i]});
        continue;
      }
      if (c == PixelClass::Full) {
        ++cmp.depthCompared;
        cmp.depthOverBound += r.depthErr > r.bound;
        const double ratio = r.depthErr / r.bound;
        if (ratio > cmp.maxDepthRatio) {
          cmp.maxDepthRatio = ratio;
          cmp.maxDepthError = r.depthErr;
          cmp.boundAtMax = r.bound;
        }
      }
      if (r.textured) {
        ++cmp.texturedCompared;
        cmp.texturedOver2 += r.colorErr > 2;
        cmp.texturedOver8 += r.colorErr > 8;
        cmp.texturedMax = std::max(cmp.texturedMax, r.colorErr);
        texturedSum += r.colorErr;
      } else {
        ++cmp.colorCompared;
        cmp.colorOver1 += r.colorErr > 1;
        cmp.colorOver2 += r.colorErr > 2;
        cmp.colorMax = std::max(cmp.colorMax, r.colorErr);
      }
    }
  if (cmp.texturedCompared)
    cmp.texturedMean = texturedSum / static_cast<double>(cmp.texturedCompared);
  return cmp;
}

std::vector<uint8_t> diffImage(const Coverage& cov, const Image& ours, const Image& oracle,
                               const scene::FrameSpec& f, int snapping) {
  const int W = cov.width, H = cov.height;
  std::vector<uint8_t> out(static_cast<size_t>(W) * H * 4);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = static_cast<size_t>(y) * W + x;
      const PixelResult r = judge(f, cov, ours, oracle, i, snapping);
      // In the order of Verdict: agree (replaced by ours' dimmed grey), PARTIAL, coverage,
      // depth, colour, textured colour.
      static constexpr uint8_t kColors[][3] = {{0, 0, 0},     {140, 140, 140}, {255, 0, 0},
                                               {255, 230, 0}, {255, 0, 255},   {0, 200, 255}};
      uint8_t rgb[3] = {kColors[int(r.verdict)][0], kColors[int(r.verdict)][1],
                        kColors[int(r.verdict)][2]};
      if (r.verdict == Verdict::Agree) {
        const uint32_t c = ours.color[i];
        const int luma =
            (int(c & 0xFF) * 3 + int((c >> 8) & 0xFF) * 6 + int((c >> 16) & 0xFF)) / 10;
        rgb[0] = rgb[1] = rgb[2] = static_cast<uint8_t>(luma / 3);
      }
      uint8_t* o = &out[i * 4];
      o[0] = rgb[0], o[1] = rgb[1], o[2] = rgb[2], o[3] = 255;
    }
  return out;
}

} // namespace reference
