#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <span>
#include <string>

#include <raster/draw.h>
#include <raster/framebuffer.h>
#include <raster/pipeline.h>
#include <raster/resolve.h>
#include <scene/calibration.h>

namespace scene {
namespace {

using glm::dvec2;
using glm::dvec3;

constexpr int kParams = 6;
using Params = std::array<double, kParams>;

// A unit vector uniformly on the sphere, and one on the circle.
dvec3 onSphere(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  dvec3 v;
  do
    v = dvec3(g(rng), g(rng), g(rng));
  while (glm::length(v) < 1e-6);
  return glm::normalize(v);
}

// Where a body point lands in a camera's picture: pixels from the rectangle's top-left,
// x right, y down.
dvec2 picturePixel(const PhotoCamera& c, const dvec3& p) {
  const glm::dvec4 q = c.clipFromBody() * glm::dvec4(p, 1.0);
  return {(q.x / q.w + 1.0) * 0.5 * c.rect.z, (1.0 - q.y / q.w) * 0.5 * c.rect.w};
}

// The same camera's picture at n times its resolution: a pixel's n x n samples.
PhotoCamera magnified(PhotoCamera c, int n) {
  c.rect *= n;
  c.shift *= double(n);
  return c;
}

// Draws into `target` the silhouette that camera `c` sees of the triangles `indices` of `m`:
// back faces culled, depth and primitive ids only.
void drawSilhouette(raster::Rasterizer& rz, raster::Framebuffer& target, const Mesh& m,
                    std::span<const uint32_t> indices, const PhotoCamera& c) {
  raster::DrawCall d;
  d.positions = m.positions;
  d.indices = indices;
  d.clipFromObject = c.clipFromBody();
  d.state.cullBackFaces = true;
  d.state.colorWrite = false;
  rz.draw(target, {&d, 1}, raster::ClearValues{});
}

// Nelder-Mead on f from x0 with the initial simplex x0 + step e_i; stops when the best and
// worst values agree and the simplex is smaller than `tol`, or after maxEvals.
Params nelderMead(const std::function<double(const Params&)>& f, Params x0, double step, double tol,
                  int maxEvals) {
  std::array<Params, kParams + 1> x;
  std::array<double, kParams + 1> y;
  for (int i = 0; i <= kParams; ++i) {
    x[i] = x0;
    if (i > 0)
      x[i][i - 1] += step;
    y[i] = f(x[i]);
  }
  int used = kParams + 1;
  std::array<int, kParams + 1> order;
  while (used < maxEvals) {
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return y[a] < y[b]; });
    const int best = order[0], worst = order[kParams], second = order[kParams - 1];
    double size = 0.0;
    for (int i = 0; i <= kParams; ++i)
      for (int k = 0; k < kParams; ++k)
        size = std::max(size, std::abs(x[i][k] - x[best][k]));
    if (size < tol)
      break;
    Params c{};
    for (int i = 0; i <= kParams; ++i)
      if (i != worst)
        for (int k = 0; k < kParams; ++k)
          c[k] += x[i][k] / kParams;
    auto along = [&](double t) {
      Params p;
      for (int k = 0; k < kParams; ++k)
        p[k] = c[k] + t * (x[worst][k] - c[k]);
      return p;
    };
    const Params r = along(-1.0);
    const double yr = f(r);
    ++used;
    if (yr < y[best]) {
      const Params e = along(-2.0);
      const double ye = f(e);
      ++used;
      if (ye < yr)
        x[worst] = e, y[worst] = ye;
      else
        x[worst] = r, y[worst] = yr;
    } else if (yr < y[second]) {
      x[worst] = r, y[worst] = yr;
    } else {
      const Params k = yr < y[worst] ? along(-0.5) : along(0.5);
      const double yk = f(k);
      ++used;
      if (yk < std::min(yr, y[worst])) {
        x[worst] = k, y[worst] = yk;
      } else { // shrink towards the best
        for (int i = 0; i <= kParams; ++i) {
          if (i == best)
            continue;
          for (int d = 0; d < kParams; ++d)
            x[i][d] = x[best][d] + 0.5 * (x[i][d] - x[best][d]);
          y[i] = f(x[i]);
          ++used;
        }
      }
    }
  }
  const int best = int(std::min_element(y.begin(), y.end()) - y.begin());
  return x[best];
}

// The pixel centres on either side of the silhouette's boundary in a photograph, in
// picture pixels (x right, y down from the rectangle's top-left): of each two 4-adjacent
// pixels of which one is inside and one outside, both centres, and which is inside.
struct BoundaryPoints {
  std::vector<dvec2> points;
  std::vector<uint8_t> inside;
};
BoundaryPoints boundaryPoints(const std::vector<uint8_t>& photo, int w, int h) {
  BoundaryPoints out;
  auto in = [&](int x, int y) { return photo[size_t(h - 1 - y) * w + x] != 0; }; // y down
  auto add = [&](int x, int y) {
    out.points.emplace_back(x + 0.5, y + 0.5);
    out.inside.push_back(in(x, y));
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x + 1 < w && in(x, y) != in(x + 1, y))
        add(x, y), add(x + 1, y);
      if (y + 1 < h && in(x, y) != in(x, y + 1))
        add(x, y), add(x, y + 1);
    }
  return out;
}

// The signed distances (pixels; positive outside) from points to the silhouette a camera
// sees: the mesh's contour edges (between a face towards the focal point and one away
// from it) projected, the nearest within `reach` pixels of each point, its inside the side
// of the face towards the camera. A point with no contour within reach gets +reach.
class ContourDistance {
public:
  explicit ContourDistance(const Mesh& m) : mesh_(m) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> open;
    for (uint32_t f = 0; f < m.triangles(); ++f)
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = m.indices[3 * f + k], b = m.indices[3 * f + (k + 1) % 3];
        auto it = open.find({b, a});
        if (it != open.end()) {
          edges_.push_back({a, b, f, it->second});
          open.erase(it);
        } else {
          open[{a, b}] = f;
        }
      }
  }

  std::vector<double> operator()(const PhotoCamera& c, const std::vector<dvec2>& points,
                                 double reach) const {
    const glm::dmat4 clip = c.clipFromBody();
    std::vector<dvec2> px(mesh_.positions.size());
    for (size_t v = 0; v < px.size(); ++v) {
      const glm::dvec4 q = clip * glm::dvec4(dvec3(mesh_.positions[v]), 1.0);
      px[v] = {(q.x / q.w + 1.0) * 0.5 * c.rect.z, (1.0 - q.y / q.w) * 0.5 * c.rect.w};
    }
    const size_t nf = mesh_.triangles();
    std::vector<uint8_t> towards(nf);
    for (size_t f = 0; f < nf; ++f) {
      const uint32_t* i = &mesh_.indices[3 * f];
      const dvec3 a(mesh_.positions[i[0]]), b(mesh_.positions[i[1]]), e(mesh_.positions[i[2]]);
      towards[f] = glm::dot(glm::cross(b - a, e - a), c.focal - a) > 0.0;
    }
    // The contour segments, and a grid of cells `reach` pixels wide over them.
    struct Segment {
      dvec2 a, b, inside; // `inside`: the third vertex of the face towards the camera
    };
    std::vector<Segment> segs;
    for (const Edge& e : edges_)
      if (towards[e.f0] != towards[e.f1]) {
        const uint32_t f = towards[e.f0] ? e.f0 : e.f1;
        uint32_t third = 0;
        for (int k = 0; k < 3; ++k)
          if (mesh_.indices[3 * f + k] != e.a && mesh_.indices[3 * f + k] != e.b)
            third = mesh_.indices[3 * f + k];
        segs.push_back({px[e.a], px[e.b], px[third]});
      }
    const int gw = int(c.rect.z / reach) + 3, gh = int(c.rect.w / reach) + 3;
    std::vector<std::vector<uint32_t>> grid(size_t(gw) * gh);
    auto cellOf = [&](double v, int n) {
      return std::clamp(int(std::floor(v / reach)) + 1, 0, n - 1);
    };
    for (uint32_t s = 0; s < segs.size(); ++s) {
      const dvec2 lo = glm::min(segs[s].a, segs[s].b), hi = glm::max(segs[s].a, segs[s].b);
      for (int gy = cellOf(lo.y, gh); gy <= cellOf(hi.y, gh); ++gy)
        for (int gx = cellOf(lo.x, gw); gx <= cellOf(hi.x, gw); ++gx)
          grid[size_t(gy) * gw + gx].push_back(s);
    }
    std::vector<double> r(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      const dvec2 p = points[i];
      double best = reach * reach, sign = 1.0;
      bool found = false;
      const int cx = cellOf(p.x, gw), cy = cellOf(p.y, gh);
      for (int gy = std::max(0, cy - 1); gy <= std::min(gh - 1, cy + 1); ++gy)
        for (int gx = std::max(0, cx - 1); gx <= std::min(gw - 1, cx + 1); ++gx)
          for (uint32_t s : grid[size_t(gy) * gw + gx]) {
            const Segment& g = segs[s];
            const dvec2 d = g.b - g.a;
            const double len2 = glm::dot(d, d);
            const double t = len2 > 0 ? std::clamp(glm::dot(p - g.a, d) / len2, 0.0, 1.0) : 0.0;
            const dvec2 q = g.a + t * d;
            const double dist2 = glm::dot(p - q, p - q);
            if (dist2 < best) {
              auto side = [&](dvec2 x) { return d.x * (x.y - g.a.y) - d.y * (x.x - g.a.x); };
              best = dist2, found = true;
              sign = side(p) * side(g.inside) > 0.0 ? -1.0 : 1.0;
            }
          }
      r[i] = found ? sign * std::sqrt(best) : reach;
    }
    return r;
  }

private:
  struct Edge {
    uint32_t a, b, f0, f1;
  };
  const Mesh& mesh_;
  std::vector<Edge> edges_;
};

// Levenberg-Marquardt on the residuals f(x), the Jacobian by central differences with
// steps h; residuals beyond `cut` at the start of an iteration are left out of it.
Params levenbergMarquardt(const std::function<std::vector<double>(const Params&)>& f, Params x,
                          const Params& h, double cut, int iterations) {
  double lambda = 1e-3;
  std::vector<double> r = f(x);
  for (int it = 0; it < iterations; ++it) {
    std::vector<uint8_t> use(r.size());
    for (size_t i = 0; i < r.size(); ++i)
      use[i] = std::abs(r[i]) < cut;
    auto cost = [&](const std::vector<double>& v) {
      double c = 0.0;
      for (size_t i = 0; i < v.size(); ++i)
        c += use[i] ? std::min(v[i] * v[i], cut * cut) : 0.0;
      return c;
    };
    std::array<std::vector<double>, kParams> J;
    for (int k = 0; k < kParams; ++k) {
      Params a = x, b = x;
      a[k] += h[k], b[k] -= h[k];
      const std::vector<double> ra = f(a), rb = f(b);
      J[k].resize(r.size());
      for (size_t i = 0; i < r.size(); ++i)
        J[k][i] = (ra[i] - rb[i]) / (2 * h[k]);
    }
    double A[kParams][kParams] = {}, g[kParams] = {};
    for (size_t i = 0; i < r.size(); ++i) {
      if (!use[i])
        continue;
      for (int a = 0; a < kParams; ++a) {
        g[a] += J[a][i] * r[i];
        for (int b = 0; b < kParams; ++b)
          A[a][b] += J[a][i] * J[b][i];
      }
    }
    const double before = cost(r);
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      // (A + lambda diag A) d = -g, by Gauss-Jordan elimination with partial pivoting.
      double M[kParams][kParams + 1];
      for (int a = 0; a < kParams; ++a) {
        for (int b = 0; b < kParams; ++b)
          M[a][b] = A[a][b] + (a == b ? lambda * std::max(A[a][a], 1e-12) : 0.0);
        M[a][kParams] = -g[a];
      }
      for (int col = 0; col < kParams; ++col) {
        int piv = col;
        for (int row = col + 1; row < kParams; ++row)
          if (std::abs(M[row][col]) > std::abs(M[piv][col]))
            piv = row;
        std::swap(M[col], M[piv]);
        if (M[col][col] == 0.0)
          continue;
        for (int row = 0; row < kParams; ++row)
          if (row != col) {
            const double m = M[row][col] / M[col][col];
            for (int k = col; k <= kParams; ++k)
              M[row][k] -= m * M[col][k];
          }
      }
      Params next = x;
      for (int a = 0; a < kParams; ++a)
        next[a] += M[a][a] == 0.0 ? 0.0 : M[a][kParams] / M[a][a];
      const std::vector<double> rn = f(next);
      if (cost(rn) < before) {
        x = next, r = rn, improved = true;
        lambda = std::max(lambda * 0.3, 1e-9);
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved)
      break;
  }
  return x;
}

// Nelder-Mead from x, restarted from its best with the simplex halved each time (from
// `step`) until a restart at a step under 1 finds nothing better.
Params restarted(const std::function<double(const Params&)>& f, Params x, double step) {
  double best = f(x);
  for (; step > 0.01; step *= 0.5) {
    const Params next = nelderMead(f, x, step, 1e-3, 1500);
    const double v = f(next);
    if (v >= best && step < 1.0)
      break;
    if (v < best)
      best = v, x = next;
  }
  return x;
}

} // namespace

std::array<PhotoCamera, kPhotoViews>
perturbCameras(const std::array<PhotoCamera, kPhotoViews>& cams, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> half(0.5, 1.0), angle(0.0, 2.0 * M_PI);
  std::array<PhotoCamera, kPhotoViews> out = cams;
  for (PhotoCamera& c : out) {
    c.focal += kPerturbFocal * half(rng) * onSphere(rng);
    const double a = angle(rng);
    c.shift += kPerturbShiftPx * half(rng) * dvec2(std::cos(a), std::sin(a));
    c.scale *= 1.0 + (rng() % 2 ? 1.0 : -1.0) * kPerturbScale * half(rng);
  }
  return out;
}

std::vector<uint8_t> silhouetteOf(const Mesh& outer, const PhotoCamera& cam) {
  raster::Framebuffer fb(cam.rect.z, cam.rect.w);
  raster::Rasterizer rz;
  drawSilhouette(rz, fb, outer, outer.indices, cam);
  const std::vector<uint32_t> prim = raster::resolvePrimitive(fb);
  std::vector<uint8_t> m(prim.size());
  for (size_t k = 0; k < prim.size(); ++k)
    m[k] = prim[k] != raster::kNoPrimitive;
  return m;
}

std::vector<uint16_t> silhouetteSamples(const Mesh& outer,
                                        const std::array<PhotoCamera, kPhotoViews>& cameras) {
  constexpr int n = kSilhouetteSamples;
  std::vector<uint16_t> samples(size_t(kCompositeSize) * kCompositeSize, 0);
  for (const PhotoCamera& c : cameras) {
    const std::vector<uint8_t> fine = silhouetteOf(outer, magnified(c, n));
    const int w = c.rect.z, h = c.rect.w;
    for (int y = 0; y < h; ++y) {
      uint16_t* row =
          &samples[size_t(kCompositeSize - c.rect.y - h + y) * kCompositeSize + c.rect.x];
      for (int x = 0; x < w; ++x)
        for (int sy = 0; sy < n; ++sy)
          for (int sx = 0; sx < n; ++sx)
            if (fine[size_t(n * y + sy) * (n * w) + n * x + sx])
              row[x] = uint16_t(row[x] | 1u << (n * sy + sx));
    }
  }
  return samples;
}

CameraFit fitCamera(const Mesh& outer, const Mesh& coarse, const std::vector<uint8_t>& silhouettes,
                    const std::vector<uint16_t>& samples, const PhotoCamera& start,
                    const PhotoCamera& truth) {
  const int w = start.rect.z, h = start.rect.w;
  // The photograph's silhouette in the rectangle, at its pixels' centres and at their
  // samples; rows from its bottom.
  constexpr int n = kSilhouetteSamples;
  std::vector<uint8_t> photo(size_t(w) * h), photoFine(size_t(n * w) * (n * h));
  for (int y = 0; y < h; ++y) {
    const size_t row = size_t(kCompositeSize - start.rect.y - h + y) * kCompositeSize;
    for (int x = 0; x < w; ++x) {
      photo[size_t(y) * w + x] = silhouettes[row + start.rect.x + x];
      const uint16_t bits = samples[row + start.rect.x + x];
      for (int sy = 0; sy < n; ++sy)
        for (int sx = 0; sx < n; ++sx)
          photoFine[size_t(n * y + sy) * (n * w) + n * x + sx] = (bits >> (n * sy + sx)) & 1;
    }
  }
  const Bounds box = boundsOf(outer);
  const dvec3 centre = 0.5 * (box.lo + box.hi);
  const dvec3 fwd = glm::normalize(start.direction);
  const dvec3 right = glm::normalize(glm::cross(fwd, start.up)), up = glm::cross(right, fwd);
  const double depth = glm::dot(centre - start.focal, fwd);

  // The camera of a parameter vector: the focal point's offset (cm along right, up, back),
  // the shift (px) and log scale (units of 0.5 %) of the picture, compensated so that the
  // centre's image moves only with the last three.
  auto cameraOf = [&](const Params& x) {
    PhotoCamera c = start;
    const double back = 0.01 * x[2];
    c.focal = start.focal + 0.01 * (x[0] * right + x[1] * up - x[2] * fwd);
    c.scale = start.scale * std::exp(0.005 * x[5]);
    PhotoCamera still = c; // the same picture from the starting focal point
    still.focal = start.focal;
    c.scale *= (depth + back) / depth;
    c.shift = start.shift + dvec2(x[3], x[4]);
    still.shift = c.shift;
    c.shift += picturePixel(still, centre) - picturePixel(c, centre);
    return c;
  };
  CameraFit fit;
  raster::Rasterizer rz;
  raster::Framebuffer fb(w, h);
  auto drawInto = [&](raster::Framebuffer& target, const Mesh& m, std::span<const uint32_t> indices,
                      const PhotoCamera& c) {
    drawSilhouette(rz, target, m, indices, c);
    ++fit.evaluations;
  };
  // The pixels where the silhouette of `m` and the photograph's differ, and their IoU.
  auto differing = [&](const Mesh& m, const PhotoCamera& c, double* iou) {
    drawInto(fb, m, m.indices, c);
    size_t both = 0, either = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const bool a = fb.primitive(x, y) != raster::kNoPrimitive, b = photo[size_t(y) * w + x];
        both += a && b;
        either += a || b;
      }
    if (iou)
      *iou = either ? double(both) / double(either) : 0.0;
    return double(either - both);
  };

  // 1. Nelder-Mead on the count of differing pixels, with the coarse mesh (fast; its
  // silhouette is within a pixel of the full one's), restarted with a smaller simplex each
  // time until a restart finds nothing better.
  differing(outer, start, &fit.startIou);
  auto count = [&](const Params& x) { return differing(coarse, cameraOf(x), nullptr); };
  Params x = restarted(count, Params{}, 1.0);

  // 2. The full mesh, sub-pixel where a count of pixels is not: every pixel centre beside
  // the photograph's boundary must fall on its side of the silhouette, and one that does
  // not costs its distance to the silhouette's projected edges (Levenberg-Marquardt on
  // those residuals), after Nelder-Mead on the count of pixels. Only triangles near the
  // boundary can cover those centres: the others are left out of the drawing. `mask`:
  // the photograph's silhouette at `mag` samples a pixel along each axis (W x H, rows from
  // the bottom), drawn into `target` by the camera magnified as much.
  const ContourDistance contour(outer);
  auto refine = [&](const std::vector<uint8_t>& mask, int mag, raster::Framebuffer& target,
                    const Params& from, double step) {
    const int W = w * mag, H = h * mag;
    auto at = [&](const Params& p) { return magnified(cameraOf(p), mag); };
    const BoundaryPoints boundary = boundaryPoints(mask, W, H);
    std::vector<uint32_t> band;
    std::vector<uint8_t> nearBoundary(size_t(W) * H, 0); // rows from the top
    const int reach = 12;                                // how far the camera may still move
    for (const dvec2& p : boundary.points)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const int px = int(p.x) + dx, py = int(p.y) + dy;
          if (px >= 0 && px < W && py >= 0 && py < H)
            nearBoundary[size_t(py) * W + px] = 1;
        }
    const PhotoCamera c = at(from);
    for (size_t t = 0; t < outer.triangles(); ++t) {
      bool nearby = false;
      for (int k = 0; k < 3 && !nearby; ++k) {
        const dvec2 q = picturePixel(c, dvec3(outer.positions[outer.indices[3 * t + k]]));
        const int px = int(std::floor(q.x)), py = int(std::floor(q.y));
        nearby = px >= 0 && px < W && py >= 0 && py < H && nearBoundary[size_t(py) * W + px];
      }
      if (nearby)
        band.insert(band.end(), &outer.indices[3 * t], &outer.indices[3 * t] + 3);
    }
    // The count again, on the full mesh near the boundary only.
    std::vector<uint32_t> bandPixels;
    for (int y = 0; y < H; ++y)
      for (int x2 = 0; x2 < W; ++x2)
        if (nearBoundary[size_t(H - 1 - y) * W + x2])
          bandPixels.push_back(uint32_t(y * W + x2));
    auto bandCount = [&](const Params& p) {
      drawInto(target, outer, band, at(p));
      double wrong = 0;
      for (uint32_t k : bandPixels)
        wrong +=
            (target.primitive(int(k % W), int(k / W)) != raster::kNoPrimitive) != bool(mask[k]);
      return wrong;
    };
    Params x2 = restarted(bandCount, from, step);
    auto residuals = [&](const Params& p) {
      const PhotoCamera cp = at(p);
      std::vector<double> r = contour(cp, boundary.points, 4.0);
      drawInto(target, outer, band, cp);
      for (size_t i = 0; i < r.size(); ++i) {
        const glm::ivec2 px(boundary.points[i]); // the centre's pixel
        const bool covered = target.primitive(px.x, H - 1 - px.y) != raster::kNoPrimitive;
        r[i] = covered == bool(boundary.inside[i]) ? 0.0 : std::abs(r[i]);
      }
      return r;
    };
    return levenbergMarquardt(residuals, x2, {0.02, 0.02, 0.05, 0.01, 0.01, 0.01}, 4.0, 30);
  };
  x = refine(photo, 1, fb, x, 2.0);

  // 3. Finer than a pixel: the same against the silhouette's samples, kSilhouetteSamples^2 a
  // pixel. What the silhouette says of a focal point moved sideways against a picture
  // moved is a few hundredths of a pixel of parallax (docs/adaptive.md): pixel centres
  // alone leave it open, the samples pin it.
  raster::Framebuffer fine(kSilhouetteSamples * w, kSilhouetteSamples * h);
  x = refine(photoFine, kSilhouetteSamples, fine, x, 0.5);
  fit.name = start.name;
  fit.fitted = cameraOf(x);
  differing(outer, fit.fitted, &fit.iou);
  auto errors = [&](const PhotoCamera& c, double& focal, double& shift, double& scale,
                    double& image) {
    focal = 1000.0 * glm::length(c.focal - truth.focal);
    shift = glm::length(c.shift - truth.shift);
    scale = std::abs(c.scale / truth.scale - 1.0);
    double sum = 0.0;
    for (const glm::vec3& v : outer.positions) {
      const dvec2 e = picturePixel(c, dvec3(v)) - picturePixel(truth, dvec3(v));
      sum += glm::dot(e, e);
    }
    image = std::sqrt(sum / double(outer.positions.size()));
  };
  errors(start, fit.startFocalErrorMm, fit.startShiftErrorPx, fit.startScaleError,
         fit.startImageErrorPx);
  errors(fit.fitted, fit.focalErrorMm, fit.shiftErrorPx, fit.scaleError, fit.imageErrorPx);
  return fit;
}

CalibrationReport calibrateCameras(const Mesh& outer, const Mesh& coarse,
                                   const std::vector<uint8_t>& silhouettes,
                                   const std::vector<uint16_t>& samples,
                                   const std::array<PhotoCamera, kPhotoViews>& start,
                                   const std::array<PhotoCamera, kPhotoViews>& truth) {
  CalibrationReport r;
  r.iou = 1.0;
  for (int v = 0; v < kPhotoViews; ++v) {
    r.cameras[v] = fitCamera(outer, coarse, silhouettes, samples, start[v], truth[v]);
    r.focalErrorMm = std::max(r.focalErrorMm, r.cameras[v].focalErrorMm);
    r.shiftErrorPx = std::max(r.shiftErrorPx, r.cameras[v].shiftErrorPx);
    r.imageErrorPx = std::max(r.imageErrorPx, r.cameras[v].imageErrorPx);
    r.iou = std::min(r.iou, r.cameras[v].iou);
  }
  return r;
}

} // namespace scene
