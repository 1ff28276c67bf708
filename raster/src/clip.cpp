// clip: trivial accept and reject by outcodes; Sutherland-Hodgman clipping in double
// against the guard band, near, far, w > 0 and the user planes, for the rest.
//
// Every clipped vertex carries its barycentric coordinates in the submitted triangle,
// so setup can interpolate the original attributes exactly. An edge shared by two
// triangles is always cut from the same end (the one nearer the plane; see intersect),
// so both get bit-identical points and the mesh stays watertight.
#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

#include "stages.h"

namespace raster::detail {
namespace {

struct PolyVertex {
  glm::dvec4 clip;
  glm::dvec3 bary;
  double user[kMaxClipPlanes];
};

double planeDistance(const PolyVertex& v, int plane, const Viewport& vp) {
  const glm::dvec4& c = v.clip;
  switch (plane) {
  case 0:
    return c.x + vp.guardX * c.w;
  case 1:
    return vp.guardX * c.w - c.x;
  case 2:
    return c.y + vp.guardY * c.w;
  case 3:
    return vp.guardY * c.w - c.y;
  case 4:
    return c.z + c.w;
  case 5:
    return c.w - c.z;
  case 6:
    return c.w - static_cast<double>(kMinW);
  default:
    return v.user[plane - kFixedPlanes];
  }
}

// The user distances past the draw's last enabled plane (nUser) are 0 in every vertex, so
// they are neither compared nor interpolated.
bool lexLess(const PolyVertex& a, const PolyVertex& b, int nUser) {
  for (int k = 0; k < 4; ++k)
    if (a.clip[k] != b.clip[k])
      return a.clip[k] < b.clip[k];
  return std::lexicographical_compare(a.user, a.user + nUser, b.user, b.user + nUser);
}

// The point where the edge a-b crosses the plane (da, db: distances, opposite signs), written
// to r, computed from the end nearer the plane (t <= 1/2), ties going to the lexicographically
// smaller end. From the far end, t rounds to 1 when the ends differ enormously in size
// (w = 4e36 at one end, 9e-36 at the other) and a + t (b - a) cancels to w = 0; from the
// near end the step is small and nothing cancels. Both triangles that share an edge see
// the same ends and distances, so they cut it from the same end, to the same point. The
// user distances past nUser are left unset: nothing reads them.
void intersect(const PolyVertex& a, double da, const PolyVertex& b, double db, int nUser,
               PolyVertex& r) {
  if (std::abs(db) < std::abs(da) || (std::abs(db) == std::abs(da) && lexLess(b, a, nUser)))
    return intersect(b, db, a, da, nUser, r);
  const double t = da / (da - db);
  r.clip = a.clip + t * (b.clip - a.clip);
  r.bary = a.bary + t * (b.bary - a.bary);
  for (int i = 0; i < nUser; ++i)
    r.user[i] = a.user[i] + t * (b.user[i] - a.user[i]);
}

} // namespace

// The polygon is a list of indices into a pool of vertices (the corners, then each cut's
// new points), so that a plane's pass copies indices, not vertices, and each vertex's
// distance to the plane is computed once.
void clipTriangle(const DrawCall& draw, const TransformedVertices& v, const Viewport& vp,
                  uint32_t t, const uint32_t idx[3], ClipOutput& out) {
  // A convex polygon gains at most one vertex a plane, from at most two new points.
  PolyVertex pool[3 + 2 * kAllPlanes];
  uint8_t bufA[3 + kAllPlanes], bufB[3 + kAllPlanes];
  double dist[3 + kAllPlanes];
  const size_t nVertices = draw.positions.size();
  ++out.needClipping;
  uint8_t* in = bufA;
  uint8_t* next = bufB;
  int n = 3, pooled = 3;
  const int nUser = userPlaneCount(draw.clipPlaneMask);
  for (int k = 0; k < 3; ++k) {
    pool[k].clip = glm::dvec4(v.clip[idx[k]]);
    pool[k].bary = glm::dvec3(kCornerBary[k]);
    for (int i = 0; i < nUser; ++i)
      pool[k].user[i] = v.planeDistances[i * nVertices + idx[k]];
    in[k] = static_cast<uint8_t>(k);
  }
  const uint32_t planes = v.outcodes[idx[0]] | v.outcodes[idx[1]] | v.outcodes[idx[2]];
  for (int p = 0; p < kAllPlanes && n >= 3; ++p) {
    if (!(planes & (1u << p)))
      continue;
    for (int k = 0; k < n; ++k)
      dist[k] = planeDistance(pool[in[k]], p, vp);
    int m = 0;
    for (int k = 0; k < n; ++k) {
      const int k1 = k + 1 == n ? 0 : k + 1;
      const double da = dist[k], db = dist[k1];
      if (da >= 0.0)
        next[m++] = in[k];
      if ((da >= 0.0) != (db >= 0.0)) {
        intersect(pool[in[k]], da, pool[in[k1]], db, nUser, pool[pooled]);
        next[m++] = static_cast<uint8_t>(pooled++);
      }
    }
    std::swap(in, next);
    n = m;
  }
  WindowVertex wv[3 + kAllPlanes];
  for (int k = 0; k < n; ++k) {
    const int p = in[k];
    if (p < 3 && v.outcodes[idx[p]] == 0) { // a corner inside every plane: the vertex stage's
      const ProjectedVertex& pv = v.projected[idx[p]]; // toWindow, the same bit for bit
      wv[k] = {pv.XY, pv.z, pv.invW};
    } else {
      wv[k] = toWindow(glm::vec4(pool[p].clip), vp);
    }
  }
  for (int k = 1; k + 1 < n; ++k) { // fan
    out.refs.push_back({t, static_cast<uint32_t>(out.clipped.size())});
    ClippedTriangle& r = out.clipped.emplace_back();
    const int pv[3] = {0, k, k + 1};
    for (int j = 0; j < 3; ++j) {
      r.v[j] = wv[pv[j]];
      r.bary[j] = glm::vec3(pool[in[pv[j]]].bary);
    }
  }
}

void indexOutOfRange(const ClipOutput& out, uint32_t index, size_t vertices) {
  throw std::invalid_argument("draw call " + std::to_string(out.draw) + ": index " +
                              std::to_string(index) + " is out of range (" +
                              std::to_string(vertices) + " vertices)");
}

void clipTriangles(const DrawCall& draw, const TransformedVertices& v, const Viewport& vp,
                   uint32_t first, uint32_t last, ClipOutput& out) {
  const size_t nVertices = draw.positions.size();
  for (uint32_t t = first; t < last; ++t) {
    const uint32_t idx[3] = {draw.indices[3 * t], draw.indices[3 * t + 1], draw.indices[3 * t + 2]};
    if (idx[0] >= nVertices || idx[1] >= nVertices || idx[2] >= nVertices) // before any use
      indexOutOfRange(out, std::max({idx[0], idx[1], idx[2]}), nVertices);
    const uint32_t c0 = v.outcodes[idx[0]], c1 = v.outcodes[idx[1]], c2 = v.outcodes[idx[2]];
    if (c0 & c1 & c2)
      continue; // all three outside one plane
    if ((c0 | c1 | c2) & kNotFinite)
      continue; // nothing sensible to draw
    if ((c0 | c1 | c2) == 0) {
      out.refs.push_back({t, kUnclipped});
      continue;
    }
    clipTriangle(draw, v, vp, t, idx, out);
  }
}

} // namespace raster::detail
