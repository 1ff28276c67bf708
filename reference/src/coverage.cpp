// The analytic coverage of a frame (see compare.h): every triangle clipped and projected
// in double, each pixel centre classified against the band around the projected edges
// and against the depth bounds of the triangles that may be in front there.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <reference/compare.h>

#include "compose.h"

namespace reference {

size_t Coverage::count(PixelClass c) const {
  return static_cast<size_t>(std::count(cls.begin(), cls.end(), c));
}

double depthBound(double slope, int snappingRenderers) {
  return snappingRenderers * slope / 512.0 + kDepthFloat;
}

namespace {

using glm::dvec2;
using glm::dvec3;
using glm::dvec4;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Per pixel: the nearest triangle whose inside (by more than the band) holds the centre,
// the two smallest (z - bound) over inside triangles (with the first's id), and the
// smallest (z - bound) over triangles whose band holds the centre.
struct Candidates {
  std::vector<double> z1, slope1, lowInside1, lowInside2, lowBand;
  std::vector<double> highAny; // the largest (z + bound) over inside and band triangles
  std::vector<uint32_t> id1, lowId1;
  std::vector<uint8_t> band;

  explicit Candidates(size_t n)
      : z1(n, kInf), slope1(n, 0.0), lowInside1(n, kInf), lowInside2(n, kInf), lowBand(n, kInf),
        highAny(n, -kInf), id1(n, raster::kNoPrimitive), lowId1(n, raster::kNoPrimitive),
        band(n, 0) {}

  void inside(size_t i, uint32_t id, double z, double slope, double low) {
    highAny[i] = std::max(highAny[i], 2 * z - low);
    if (z < z1[i]) {
      z1[i] = z, slope1[i] = slope, id1[i] = id;
    }
    if (low < lowInside1[i]) {
      lowInside2[i] = lowInside1[i];
      lowInside1[i] = low, lowId1[i] = id;
    } else if (low < lowInside2[i]) {
      lowInside2[i] = low;
    }
  }
  void inBand(size_t i, double z, double low) {
    band[i] = 1;
    highAny[i] = std::max(highAny[i], 2 * z - low);
    lowBand[i] = std::min(lowBand[i], low);
  }
  // The class of pixel i for this layer, and the expected primitive when FULL.
  PixelClass classOf(size_t i) const {
    if (id1[i] != raster::kNoPrimitive) {
      const double otherInside = lowId1[i] == id1[i] ? lowInside2[i] : lowInside1[i];
      const double front = z1[i] + depthBound(slope1[i], 1);
      return std::min(otherInside, lowBand[i]) <= front ? PixelClass::Partial : PixelClass::Full;
    }
    return band[i] ? PixelClass::Partial : PixelClass::None;
  }
};

// Sutherland-Hodgman against dot(plane, p) >= 0, on homogeneous clip-space points.
using Polygon = std::vector<dvec4>;
Polygon clipBy(const Polygon& in, const std::vector<dvec4>& objectPoints, const dvec4& plane,
               std::vector<dvec4>& objectOut, bool planeInObjectSpace) {
  Polygon out;
  objectOut.clear();
  const size_t n = in.size();
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    const dvec4& a = planeInObjectSpace ? objectPoints[i] : in[i];
    const dvec4& b = planeInObjectSpace ? objectPoints[j] : in[j];
    const double da = glm::dot(plane, a), db = glm::dot(plane, b);
    if (da >= 0) {
      out.push_back(in[i]);
      objectOut.push_back(objectPoints[i]);
    }
    if ((da >= 0) != (db >= 0)) {
      const double t = da / (da - db);
      out.push_back(in[i] + t * (in[j] - in[i]));
      objectOut.push_back(objectPoints[i] + t * (objectPoints[j] - objectPoints[i]));
    }
  }
  return out;
}

// Adds one layer's triangles to the candidates.
void addItem(const scene::FrameSpec& f, const scene::FrameItem& it, const glm::dmat4& clipFromWorld,
             Candidates& c) {
  const int W = f.width, H = f.height;
  const glm::dmat4 A = clipFromWorld * it.worldFromObject;
  const std::vector<glm::vec3>& P = it.mesh->positions;
  const std::vector<uint32_t>& I = it.mesh->indices;
  Polygon poly, next;
  std::vector<dvec4> obj, objNext;
  std::vector<dvec3> win;
  const size_t tris = I.size() / 3;
  for (size_t t = 0; t < tris; ++t) {
    poly.clear();
    obj.clear();
    for (int k = 0; k < 3; ++k) {
      const dvec4 p(dvec3(P[I[3 * t + k]]), 1.0);
      obj.push_back(p);
      poly.push_back(A * p);
    }
    // Near (z >= -w) and far (z <= w), then the user planes in object space.
    auto cut = [&](const dvec4& plane, bool objectSpace) {
      if (poly.size() < 3)
        return;
      next = clipBy(poly, obj, plane, objNext, objectSpace);
      poly.swap(next);
      obj.swap(objNext);
    };
    cut(dvec4(0, 0, 1, 1), false);
    cut(dvec4(0, 0, -1, 1), false);
    for (const dvec4& pl : it.planes)
      cut(pl, true);
    if (poly.size() < 3)
      continue;
    win.clear();
    bool finite = true;
    for (const dvec4& q : poly) {
      if (!(q.w > 0)) {
        finite = false;
        break;
      }
      win.emplace_back((q.x / q.w + 1.0) * 0.5 * W, (q.y / q.w + 1.0) * 0.5 * H,
                       (q.z / q.w + 1.0) * 0.5);
    }
    if (!finite)
      continue;
    const size_t n = win.size();
    // The depth plane, from the fan triangle of largest area; its slope.
    double best = 0.0, zx = 0.0, zy = 0.0;
    for (size_t k = 1; k + 1 < n; ++k) {
      const dvec3 e1 = win[k] - win[0], e2 = win[k + 1] - win[0];
      const double area = e1.x * e2.y - e1.y * e2.x;
      if (std::abs(area) > std::abs(best)) {
        best = area;
        zx = (e1.z * e2.y - e2.z * e1.y) / area;
        zy = (e1.x * e2.z - e2.x * e1.z) / area;
      }
    }
    const bool degenerate = std::abs(best) < 1e-12;
    const double slope = std::abs(zx) + std::abs(zy);
    const double bound = depthBound(slope, 1);
    const double sign = best >= 0 ? 1.0 : -1.0;
    // Inward unit edge normals (for a non-degenerate convex polygon).
    std::array<dvec3, 16> edge{}; // (nx, ny, c): signed distance = nx x + ny y + c
    const size_t ne = std::min<size_t>(n, edge.size());
    double minX = kInf, maxX = -kInf, minY = kInf, maxY = -kInf;
    for (size_t k = 0; k < ne; ++k) {
      const dvec3 &a = win[k], &b = win[(k + 1) % n];
      minX = std::min(minX, a.x), maxX = std::max(maxX, a.x);
      minY = std::min(minY, a.y), maxY = std::max(maxY, a.y);
      const dvec2 d(b.x - a.x, b.y - a.y);
      const double len = std::hypot(d.x, d.y);
      if (len > 0) {
        const dvec2 nrm = sign * dvec2(-d.y, d.x) / len;
        edge[k] = dvec3(nrm.x, nrm.y, -(nrm.x * a.x + nrm.y * a.y));
      } else {
        edge[k] = dvec3(0, 0, kInf); // a zero-length edge constrains nothing
      }
    }
    const int x0 = std::max(0, static_cast<int>(std::floor(minX - kEdgeBand - 0.5)));
    const int x1 = std::min(W - 1, static_cast<int>(std::ceil(maxX + kEdgeBand - 0.5)));
    const int y0 = std::max(0, static_cast<int>(std::floor(minY - kEdgeBand - 0.5)));
    const int y1 = std::min(H - 1, static_cast<int>(std::ceil(maxY + kEdgeBand - 0.5)));
    const uint32_t id = it.primitiveBase + static_cast<uint32_t>(t);
    auto segmentDistance = [&](double px, double py) {
      double d = kInf;
      for (size_t k = 0; k < ne; ++k) {
        const dvec3 &a = win[k], &b = win[(k + 1) % n];
        const dvec2 ab(b.x - a.x, b.y - a.y), ap(px - a.x, py - a.y);
        const double l2 = glm::dot(ab, ab);
        const double s = l2 > 0 ? std::clamp(glm::dot(ap, ab) / l2, 0.0, 1.0) : 0.0;
        d = std::min(d, glm::length(ap - s * ab));
      }
      return d;
    };
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const size_t i = static_cast<size_t>(y) * W + x;
        const double z = win[0].z + zx * (px - win[0].x) + zy * (py - win[0].y);
        if (degenerate) {
          if (segmentDistance(px, py) <= kEdgeBand)
            c.inBand(i, z, z - bound);
          continue;
        }
        double s = kInf;
        for (size_t k = 0; k < ne; ++k)
          s = std::min(s, edge[k].x * px + edge[k].y * py + edge[k].z);
        if (s < -kEdgeBand)
          continue;
        if (s > kEdgeBand)
          c.inside(i, id, z, slope, z - bound);
        else if (s >= 0 || segmentDistance(px, py) <= kEdgeBand)
          c.inBand(i, z, z - bound);
      }
  }
}

} // namespace

Coverage classify(const scene::FrameSpec& f) {
  const glm::dmat4 clipFromWorld = detail::clipFromWorld(f.site);
  const size_t n = static_cast<size_t>(f.width) * f.height;
  Candidates front(n), back(n), blended(n);
  for (const scene::FrameItem& it : f.items)
    addItem(f, it, clipFromWorld,
            it.blend != raster::Blend::None ? blended
            : it.background                 ? back
                                            : front);
  Coverage cov;
  cov.width = f.width, cov.height = f.height;
  cov.cls.assign(n, PixelClass::None);
  cov.prim.assign(n, raster::kNoPrimitive);
  cov.depthSlope.assign(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    PixelClass c = front.classOf(i);
    if (c == PixelClass::Full) {
      cov.prim[i] = front.id1[i];
      cov.depthSlope[i] = front.slope1[i];
    } else if (c == PixelClass::None) {
      // Only the background can be there; it writes no depth.
      c = back.band[i]                          ? PixelClass::Partial
          : back.id1[i] != raster::kNoPrimitive ? PixelClass::Full
                                                : PixelClass::None;
      if (c == PixelClass::Full)
        cov.prim[i] = back.id1[i];
    }
    // Blended items change the colour but not the surface: partial on their edges, and
    // where their depth could tie with the surface's (the depth test may go either way).
    if (blended.band[i])
      c = PixelClass::Partial;
    else if (blended.id1[i] != raster::kNoPrimitive && front.id1[i] != raster::kNoPrimitive) {
      const double frontLow = front.z1[i] - depthBound(front.slope1[i], 1);
      const double frontHigh = front.z1[i] + depthBound(front.slope1[i], 1);
      if (blended.lowInside1[i] <= frontHigh && blended.highAny[i] >= frontLow)
        c = PixelClass::Partial;
    }
    cov.cls[i] = c;
  }
  return cov;
}

} // namespace reference
