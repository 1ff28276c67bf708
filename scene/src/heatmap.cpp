#include <algorithm>
#include <cmath>

#include <projection/landing.h>
#include <scene/heatmap.h>

namespace scene {

void rampColour(double t, uint8_t* px) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = std::clamp(3.0 * t - 1.0, 0.0, 1.0);
  const double g = t < 2.0 / 3.0 ? std::clamp(3.0 * t, 0.0, 1.0) : 3.0 * (1.0 - t);
  const double b = std::clamp(1.0 - 1.5 * t, 0.0, 1.0) * 0.8 + 0.2 * (1.0 - t);
  px[0] = static_cast<uint8_t>(std::lround(255 * r));
  px[1] = static_cast<uint8_t>(std::lround(255 * g));
  px[2] = static_cast<uint8_t>(std::lround(255 * b));
  px[3] = 255;
}

std::vector<uint8_t> heatMap(const std::vector<double>& values, int width, int height, double lo,
                             double hi) {
  std::vector<uint8_t> rgba(static_cast<size_t>(width) * height * 4, 0);
  const bool constant = !(hi - lo > 1e-9 * std::max(1.0, std::abs(hi)));
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const double x = values[static_cast<size_t>(j) * width + i];
      uint8_t* px = &rgba[(static_cast<size_t>(j) * width + i) * 4];
      px[3] = 255;
      if (std::isfinite(x))
        rampColour(constant ? 0.0 : (x - lo) / (hi - lo), px);
      else
        px[0] = px[1] = px[2] = 255;
    }
  return rgba;
}

std::vector<uint8_t> landingErrorMap(const projection::dmat4& K, const projection::Viewing& v,
                                     const projection::ProjectorModel& p, int width, int height,
                                     double scaleMm) {
  std::vector<uint8_t> rgba(static_cast<size_t>(width) * height * 4, 0);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const projection::dvec2 q(-1.0 + 2.0 * (i + 0.5) / width, -1.0 + 2.0 * (j + 0.5) / height);
      uint8_t* px = &rgba[(static_cast<size_t>(j) * width + i) * 4];
      px[3] = 255;
      if (!p.ndcLighting(v.windowPoint(q)))
        continue;
      const projection::LandingPoint l = projection::landingOf(K, v, p, q);
      if (!l.shown) {
        px[0] = 255;
        px[2] = 255;
        continue;
      }
      rampColour(l.errorMm / scaleMm, px);
    }
  return rgba;
}

} // namespace scene
