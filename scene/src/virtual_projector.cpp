#include <algorithm>
#include <cmath>
#include <numbers>

#include <raster/pipeline.h>
#include <raster/resolve.h>
#include <scene/virtual_projector.h>

namespace scene {
namespace {

constexpr int kDiscSegments = 64;

// Window NDC -> millimetres on the window, from its centre along h and u.
dvec2 toMm(const projection::Viewing& v, const dvec2& q) {
  return dvec2(q.x * 0.5 * v.width, q.y * 0.5 * v.height) * 1e3;
}

// Largest distance of points from their least-squares (orthogonal) line.
double straightness(const std::vector<dvec2>& pts) {
  if (pts.size() < 3)
    return 0.0;
  dvec2 mean(0.0);
  for (const dvec2& p : pts)
    mean += p;
  mean /= static_cast<double>(pts.size());
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (const dvec2& p : pts) {
    const dvec2 d = p - mean;
    sxx += d.x * d.x;
    sxy += d.x * d.y;
    syy += d.y * d.y;
  }
  // The line's direction: the principal axis of the scatter.
  const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  const dvec2 normal(-std::sin(angle), std::cos(angle));
  double worst = 0.0;
  for (const dvec2& p : pts)
    worst = std::max(worst, std::abs(glm::dot(p - mean, normal)));
  return worst;
}

} // namespace

float GrayImage::sample(const dvec2& pixel) const {
  const double x = pixel.x - 0.5, y = pixel.y - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  const double tx = x - fx, ty = y - fy;
  auto value = [&](int a, int b) -> double {
    return a < 0 || b < 0 || a >= width || b >= height ? 0.0 : at(a, b);
  };
  const double bottom = value(i, j) * (1.0 - tx) + value(i + 1, j) * tx;
  const double top = value(i, j + 1) * (1.0 - tx) + value(i + 1, j + 1) * tx;
  return static_cast<float>(bottom * (1.0 - ty) + top * ty);
}

std::vector<uint8_t> GrayImage::toRgba8() const {
  std::vector<uint8_t> out(static_cast<size_t>(width) * height * 4);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const float v = std::clamp(at(i, j), 0.0f, 1.0f);
      uint8_t* px = &out[(static_cast<size_t>(j) * width + i) * 4];
      px[0] = px[1] = px[2] = static_cast<uint8_t>(std::lround(v * 255.0f));
      px[3] = 255;
    }
  return out;
}

PatternMesh dotPattern(const projection::Viewing& v, const DotPattern& pattern) {
  PatternMesh pm;
  pm.spacing = pattern.spacingFraction * std::min(v.width, v.height);
  pm.radius = pattern.radiusFraction * pm.spacing;
  pm.columns = std::max(1, static_cast<int>(std::floor(v.width / pm.spacing + 1e-9)) - 1);
  pm.rows = std::max(1, static_cast<int>(std::floor(v.height / pm.spacing + 1e-9)) - 1);
  const double behind = 1e-4 * v.d;
  for (int r = 0; r < pm.rows; ++r)
    for (int c = 0; c < pm.columns; ++c) {
      const dvec2 q((c - 0.5 * (pm.columns - 1)) * pm.spacing / (0.5 * v.width),
                    (r - 0.5 * (pm.rows - 1)) * pm.spacing / (0.5 * v.height));
      const dvec3 centre = v.windowPoint(q) - behind * v.n;
      // Where the eye sees it: the ray from the eye through the centre meets the window
      // plane at parameter d / (d + behind).
      const dvec3 seen = v.VP + (centre - v.VP) * (v.d / (v.d + behind));
      pm.dots.push_back(v.windowNdc(seen));
      const uint32_t first = static_cast<uint32_t>(pm.mesh.positions.size());
      pm.mesh.positions.push_back(glm::vec3(centre));
      pm.mesh.normals.push_back(glm::vec3(v.n));
      for (int k = 0; k < kDiscSegments; ++k) {
        const double a = 2.0 * std::numbers::pi * k / kDiscSegments;
        const dvec3 p = centre + pm.radius * (std::cos(a) * v.h + std::sin(a) * v.u);
        pm.mesh.positions.push_back(glm::vec3(p));
        pm.mesh.normals.push_back(glm::vec3(v.n));
        const uint32_t a0 = first + 1 + static_cast<uint32_t>(k);
        const uint32_t a1 = first + 1 + static_cast<uint32_t>((k + 1) % kDiscSegments);
        pm.mesh.indices.insert(pm.mesh.indices.end(), {first, a0, a1});
      }
    }
  return pm;
}

GrayImage renderFrame(const Mesh& mesh, const dmat4& clipFromWorld, glm::ivec2 resolution,
                      int supersampling) {
  int f = std::max(1, supersampling);
  while (f > 1 && std::max(resolution.x, resolution.y) * f > raster::kMaxTargetSize)
    --f;
  raster::DrawCall d;
  d.positions = mesh.positions;
  d.indices = mesh.indices;
  d.clipFromObject = clipFromWorld;
  d.state.depthTest = false;
  d.state.depthWrite = false;
  d.state.shading = raster::Shading::Flat;
  d.state.color = glm::vec4(1.0f);
  raster::Framebuffer fb(resolution.x * f, resolution.y * f);
  raster::Rasterizer r;
  r.draw(fb, std::span<const raster::DrawCall>(&d, 1), raster::ClearValues{});
  const std::vector<uint8_t> rgba = raster::resolveColor(fb); // rows bottom-up, as g
  GrayImage g;
  g.width = resolution.x;
  g.height = resolution.y;
  g.values.assign(static_cast<size_t>(g.width) * g.height, 0.0f);
  const size_t fineWidth = static_cast<size_t>(fb.width());
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      int sum = 0;
      for (int b = 0; b < f; ++b) {
        const size_t fineRow = static_cast<size_t>(j * f + b);
        for (int a = 0; a < f; ++a)
          sum += rgba[(fineRow * fineWidth + static_cast<size_t>(i * f + a)) * 4];
      }
      g.values[static_cast<size_t>(j) * g.width + i] =
          static_cast<float>(sum) / static_cast<float>(255 * f * f);
    }
  return g;
}

GrayImage simulateWindow(const GrayImage& frame, const projection::Viewing& v,
                         const projection::ProjectorModel& p, int width, int height) {
  GrayImage w;
  w.width = width;
  w.height = height;
  w.values.assign(static_cast<size_t>(width) * height, 0.0f);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const dvec2 q(-1.0 + 2.0 * (i + 0.5) / width, -1.0 + 2.0 * (j + 0.5) / height);
      const std::optional<dvec2> ndc = p.ndcLighting(v.windowPoint(q));
      if (!ndc)
        continue;
      w.values[static_cast<size_t>(j) * width + i] = frame.sample(p.ndcToPixel(*ndc));
    }
  return w;
}

PatternMeasure measurePattern(const GrayImage& window, const PatternMesh& pattern, const dmat4& K,
                              const projection::Viewing& v, const projection::ProjectorModel& p) {
  PatternMeasure m;
  const double pxPerNdcX = window.width / 2.0, pxPerNdcY = window.height / 2.0;
  const double searchX = 2.5 * pattern.radius / (0.5 * v.width) * pxPerNdcX;
  const double searchY = 2.5 * pattern.radius / (0.5 * v.height) * pxPerNdcY;
  double sumMm = 0.0;
  size_t found = 0;
  for (const dvec2& q : pattern.dots) {
    DotMeasure dm;
    dm.expected = q;
    const projection::LandingPoint l = projection::landingOf(K, v, p, q);
    if (l.shown) {
      const dvec2 hint = v.windowNdc(l.landed);
      const dvec2 c((hint.x + 1.0) * pxPerNdcX, (hint.y + 1.0) * pxPerNdcY);
      double sw = 0.0, sx = 0.0, sy = 0.0;
      for (int j = static_cast<int>(std::floor(c.y - searchY)); j <= c.y + searchY; ++j)
        for (int i = static_cast<int>(std::floor(c.x - searchX)); i <= c.x + searchX; ++i) {
          if (i < 0 || j < 0 || i >= window.width || j >= window.height)
            continue;
          const double dx = (i + 0.5 - c.x) / searchX, dy = (j + 0.5 - c.y) / searchY;
          if (dx * dx + dy * dy > 1.0)
            continue;
          const double w = window.at(i, j);
          sw += w;
          sx += w * (i + 0.5);
          sy += w * (j + 0.5);
        }
      // A dot is found when at least a fifth of its area is lit inside the circle.
      const double area = std::numbers::pi * searchX * searchY / (2.5 * 2.5);
      if (sw > 0.2 * area) {
        dm.found = true;
        dm.measured = dvec2(sx / sw / pxPerNdcX - 1.0, sy / sw / pxPerNdcY - 1.0);
        dm.errorMm = glm::length(toMm(v, dm.measured) - toMm(v, q));
        const std::optional<dvec2> a = p.ndcThrough(v.windowPoint(dm.measured));
        const std::optional<dvec2> b = p.ndcThrough(v.windowPoint(q));
        dm.errorPx = a && b ? glm::length(p.ndcToPixel(*a) - p.ndcToPixel(*b)) : 0.0;
      }
    }
    if (dm.found) {
      ++found;
      sumMm += dm.errorMm;
      m.maxMm = std::max(m.maxMm, dm.errorMm);
      m.maxPx = std::max(m.maxPx, dm.errorPx);
    } else {
      ++m.missing;
    }
    m.dots.push_back(dm);
  }
  m.meanMm = found ? sumMm / static_cast<double>(found) : 0.0;

  // Spacing and straightness, over the dots found.
  const double spacingX = 1e3 * pattern.spacing, spacingY = spacingX;
  auto dot = [&](int c, int r) -> const DotMeasure& {
    return m.dots[static_cast<size_t>(r) * static_cast<size_t>(pattern.columns) +
                  static_cast<size_t>(c)];
  };
  auto spacing = [&](const DotMeasure& a, const DotMeasure& b, double nominal) {
    if (!a.found || !b.found)
      return;
    const double dev = std::abs(glm::length(toMm(v, b.measured) - toMm(v, a.measured)) - nominal);
    m.spacingMaxDeviationMm = std::max(m.spacingMaxDeviationMm, dev);
    m.spacingRelative = std::max(m.spacingRelative, dev / nominal);
  };
  for (int r = 0; r < pattern.rows; ++r) {
    std::vector<dvec2> line;
    for (int c = 0; c < pattern.columns; ++c) {
      if (c + 1 < pattern.columns)
        spacing(dot(c, r), dot(c + 1, r), spacingX);
      if (dot(c, r).found)
        line.push_back(toMm(v, dot(c, r).measured));
    }
    m.straightnessMm = std::max(m.straightnessMm, straightness(line));
  }
  for (int c = 0; c < pattern.columns; ++c) {
    std::vector<dvec2> line;
    for (int r = 0; r < pattern.rows; ++r) {
      if (r + 1 < pattern.rows)
        spacing(dot(c, r), dot(c, r + 1), spacingY);
      if (dot(c, r).found)
        line.push_back(toMm(v, dot(c, r).measured));
    }
    m.straightnessMm = std::max(m.straightnessMm, straightness(line));
  }
  return m;
}

} // namespace scene
