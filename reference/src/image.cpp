#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <fmt/format.h>

#include <reference/image.h>
#include <scene/virtual_projector.h>

namespace reference {

Image::Image(int w, int h)
    : width(w), height(h), color(static_cast<size_t>(w) * h, raster::packRgba8(0, 0, 0, 255)),
      depth(static_cast<size_t>(w) * h, 1.0f),
      prim(static_cast<size_t>(w) * h, raster::kNoPrimitive) {}

std::vector<uint8_t> Image::rgba() const {
  std::vector<uint8_t> out(color.size() * 4);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const uint32_t c = color[index(x, y)];
      uint8_t* o = &out[index(x, y) * 4];
      for (int k = 0; k < 4; ++k)
        o[k] = static_cast<uint8_t>(c >> (8 * k));
    }
  return out;
}

Image renderOurs(const scene::FrameSpec& frame, const raster::RasterOptions& options,
                 raster::FrameStats* stats) {
  const std::vector<raster::DrawCall> draws = scene::drawCalls(frame);
  return renderOurs(frame, draws, options, stats);
}

Image renderOurs(const scene::FrameSpec& frame, std::span<const raster::DrawCall> draws,
                 const raster::RasterOptions& options, raster::FrameStats* stats) {
  raster::Framebuffer fb(frame.width, frame.height);
  raster::Rasterizer rasterizer(options);
  const raster::FrameStats s =
      rasterizer.draw(fb, draws, raster::ClearValues{raster::packRgba8(0, 0, 0, 255), 1.0f});
  if (stats)
    *stats = s;
  Image img(frame.width, frame.height);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const size_t i = img.index(x, y);
      img.color[i] = fb.color(x, y);
      img.depth[i] = fb.depth(x, y);
      img.prim[i] = fb.primitive(x, y);
    }
  img.renderer = fmt::format("ours ({}, {} threads)", raster::toString(s.isa), s.threads);
  return img;
}

ImageDifference difference(const Image& a, const Image& b) {
  ImageDifference d;
  d.map = Image(a.width, a.height);
  double sum = 0.0;
  size_t off = 0;
  for (size_t k = 0; k < a.color.size(); ++k) {
    int worst = 0;
    uint8_t ch[3];
    for (int c = 0; c < 3; ++c) {
      const int x = static_cast<int>((a.color[k] >> (8 * c)) & 0xFF);
      const int y = static_cast<int>((b.color[k] >> (8 * c)) & 0xFF);
      sum += std::abs(x - y);
      worst = std::max(worst, std::abs(x - y));
      ch[c] = static_cast<uint8_t>(std::min(255, 4 * std::abs(x - y)));
    }
    off += worst > ImageDifference::kOff;
    d.map.color[k] = raster::packRgba8(ch[0], ch[1], ch[2], 255);
  }
  d.mean = sum / (3.0 * static_cast<double>(a.color.size()));
  d.fraction = static_cast<double>(off) / static_cast<double>(a.color.size());
  return d;
}

double psnr(const Image& a, const Image& b, const std::vector<uint8_t>& mask) {
  double sum = 0.0;
  size_t n = 0;
  for (size_t k = 0; k < a.color.size(); ++k) {
    if (!mask[k])
      continue;
    ++n;
    for (int c = 0; c < 3; ++c) {
      const double d =
          double((a.color[k] >> (8 * c)) & 0xFF) - double((b.color[k] >> (8 * c)) & 0xFF);
      sum += d * d;
    }
  }
  if (n == 0)
    return std::numeric_limits<double>::quiet_NaN();
  const double mse = sum / (3.0 * static_cast<double>(n));
  return mse == 0.0 ? std::numeric_limits<double>::infinity()
                    : 10.0 * std::log10(255.0 * 255.0 / mse);
}

double ssim(const Image& a, const Image& b, const std::vector<uint8_t>& mask) {
  const int w = a.width, h = a.height;
  auto luma = [&](const Image& im) {
    std::vector<double> y(im.color.size());
    for (size_t k = 0; k < y.size(); ++k) {
      const uint32_t c = im.color[k];
      y[k] = 0.299 * double(c & 0xFF) + 0.587 * double((c >> 8) & 0xFF) +
             0.114 * double((c >> 16) & 0xFF);
    }
    return y;
  };
  const std::vector<double> x = luma(a), y = luma(b);
  constexpr int kR = 5;
  double g[2 * kR + 1];
  for (int i = -kR; i <= kR; ++i)
    g[i + kR] = std::exp(-double(i * i) / (2.0 * 1.5 * 1.5));
  // Five separable Gaussian sums (x, y, xx, yy, xy): rows, then columns.
  std::vector<std::array<double, 5>> rows(x.size());
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      std::array<double, 5> s{};
      double wsum = 0.0;
      for (int i = std::max(0, c - kR); i <= std::min(w - 1, c + kR); ++i) {
        const size_t k = size_t(r) * w + i;
        const double gi = g[i - c + kR];
        s[0] += gi * x[k], s[1] += gi * y[k], s[2] += gi * x[k] * x[k], s[3] += gi * y[k] * y[k],
            s[4] += gi * x[k] * y[k];
        wsum += gi;
      }
      for (double& v : s)
        v /= wsum;
      rows[size_t(r) * w + c] = s;
    }
  double total = 0.0;
  size_t n = 0;
  constexpr double C1 = (0.01 * 255) * (0.01 * 255), C2 = (0.03 * 255) * (0.03 * 255);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const size_t k = size_t(r) * w + c;
      if (!mask[k])
        continue;
      std::array<double, 5> s{};
      double wsum = 0.0;
      for (int i = std::max(0, r - kR); i <= std::min(h - 1, r + kR); ++i) {
        const double gi = g[i - r + kR];
        for (int j = 0; j < 5; ++j)
          s[j] += gi * rows[size_t(i) * w + c][j];
        wsum += gi;
      }
      for (double& v : s)
        v /= wsum;
      const double mx = s[0], my = s[1], vx = s[2] - mx * mx, vy = s[3] - my * my,
                   cxy = s[4] - mx * my;
      total += ((2 * mx * my + C1) * (2 * cxy + C2)) / ((mx * mx + my * my + C1) * (vx + vy + C2));
      ++n;
    }
  return n == 0 ? std::numeric_limits<double>::quiet_NaN() : total / static_cast<double>(n);
}

Image tableImage(const Image& frame, const projection::Viewing& v,
                 const projection::ProjectorModel& p, int width, int height) {
  scene::GrayImage channel[3];
  for (int c = 0; c < 3; ++c) {
    channel[c].width = frame.width;
    channel[c].height = frame.height;
    channel[c].values.resize(frame.color.size());
    for (size_t k = 0; k < frame.color.size(); ++k)
      channel[c].values[k] = static_cast<float>((frame.color[k] >> (8 * c)) & 0xFF) / 255.0f;
    channel[c] = scene::simulateWindow(channel[c], v, p, width, height);
  }
  Image out(width, height);
  auto byte = [](float x) {
    return static_cast<uint8_t>(std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f));
  };
  for (size_t k = 0; k < out.color.size(); ++k)
    out.color[k] = raster::packRgba8(byte(channel[0].values[k]), byte(channel[1].values[k]),
                                     byte(channel[2].values[k]), 255);
  return out;
}

} // namespace reference
