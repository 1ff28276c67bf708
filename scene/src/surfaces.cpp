// Iso-surfaces (OpenVDB) and decimation (OpenMesh) for the phantom.
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModBaseT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalDeviationT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>
#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <projection/errors.h>
#include <scene/lod.h>
#include <scene/surfaces.h>

namespace scene {
namespace {

using glm::dvec3;
using glm::ivec3;

uint8_t labelOf(PhantomObject o) {
  return static_cast<uint8_t>(static_cast<int>(o) + 1);
}

// The mask of a region over the box [lo, lo + n), zero outside the volume.
std::vector<float> maskOf(const Volume& v, PhantomObject o, ivec3 lo, ivec3 n) {
  std::vector<float> m(size_t(n.x) * n.y * n.z, 0.0f);
  for (int k = 0; k < n.z; ++k)
    for (int j = 0; j < n.y; ++j)
      for (int i = 0; i < n.x; ++i) {
        const ivec3 p = lo + ivec3(i, j, k);
        if (glm::any(glm::lessThan(p, ivec3(0))) || glm::any(glm::greaterThanEqual(p, v.dims)))
          continue;
        if (inRegion(o, v.labels[v.index(p.x, p.y, p.z)]))
          m[(size_t(k) * n.y + j) * n.x + i] = 1.0f;
      }
  return m;
}

// Separable filter along one axis of an n.x * n.y * n.z array (x fastest).
template <class F>
void alongAxis(std::vector<float>& a, ivec3 n, int axis, F&& f) {
  const size_t stride = axis == 0 ? 1 : axis == 1 ? size_t(n.x) : size_t(n.x) * n.y;
  const int len = n[axis];
  std::vector<float> line(len), out(len);
  for (int c = 0; c < n[(axis + 2) % 3]; ++c)
    for (int b = 0; b < n[(axis + 1) % 3]; ++b) {
      ivec3 p(0);
      p[(axis + 1) % 3] = b, p[(axis + 2) % 3] = c;
      const size_t base = (size_t(p.z) * n.y + p.y) * n.x + p.x;
      for (int t = 0; t < len; ++t)
        line[t] = a[base + t * stride];
      f(line, out);
      for (int t = 0; t < len; ++t)
        a[base + t * stride] = out[t];
    }
}

void gaussian(std::vector<float>& a, ivec3 n, double sigma) {
  constexpr int kRadius = 2;
  std::array<float, 2 * kRadius + 1> w{};
  double sum = 0.0;
  for (int t = -kRadius; t <= kRadius; ++t)
    sum += std::exp(-0.5 * t * t / (sigma * sigma));
  for (int t = -kRadius; t <= kRadius; ++t)
    w[t + kRadius] = static_cast<float>(std::exp(-0.5 * t * t / (sigma * sigma)) / sum);
  for (int axis = 0; axis < 3; ++axis)
    alongAxis(a, n, axis, [&](const std::vector<float>& in, std::vector<float>& out) {
      const int len = static_cast<int>(in.size());
      for (int t = 0; t < len; ++t) {
        float s = 0.0f;
        for (int q = -kRadius; q <= kRadius; ++q) {
          const int u = t + q;
          if (u >= 0 && u < len)
            s += w[q + kRadius] * in[u];
        }
        out[t] = s;
      }
    });
}

// Trilinear upsampling by s: (n - 1) s + 1 samples a side.
std::vector<float> upsample(const std::vector<float>& a, ivec3 n, int s, ivec3& fine) {
  if (s == 1) {
    fine = n;
    return a;
  }
  std::vector<float> cur = a;
  ivec3 size = n;
  for (int axis = 0; axis < 3; ++axis) {
    ivec3 next = size;
    next[axis] = (size[axis] - 1) * s + 1;
    std::vector<float> out(size_t(next.x) * next.y * next.z);
    const size_t inStride = axis == 0 ? 1 : axis == 1 ? size_t(size.x) : size_t(size.x) * size.y;
    const size_t outStride = axis == 0 ? 1 : axis == 1 ? size_t(next.x) : size_t(next.x) * next.y;
    for (int c = 0; c < size[(axis + 2) % 3]; ++c)
      for (int b = 0; b < size[(axis + 1) % 3]; ++b) {
        ivec3 p(0);
        p[(axis + 1) % 3] = b, p[(axis + 2) % 3] = c;
        const size_t inBase = (size_t(p.z) * size.y + p.y) * size.x + p.x;
        const size_t outBase = (size_t(p.z) * next.y + p.y) * next.x + p.x;
        for (int t = 0; t < next[axis]; ++t) {
          const int t0 = std::min(t / s, size[axis] - 2);
          const float f = static_cast<float>(t - t0 * s) / static_cast<float>(s);
          out[outBase + t * outStride] =
              (1 - f) * cur[inBase + t0 * inStride] + f * cur[inBase + (t0 + 1) * inStride];
        }
      }
    cur.swap(out);
    size = next;
  }
  fine = size;
  return cur;
}

double signedVolume(const Mesh& m) {
  double v = 0.0;
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    const dvec3 a(m.positions[m.indices[t]]), b(m.positions[m.indices[t + 1]]),
        c(m.positions[m.indices[t + 2]]);
    v += glm::dot(a, glm::cross(b, c));
  }
  return v / 6.0;
}

using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;

// A collapse may turn a face's normal by this much at most (more: the face flips).
constexpr double kMaxFlipDeg = 90.0;

OMesh toOpenMesh(const Mesh& m) {
  OMesh om;
  std::vector<OMesh::VertexHandle> vh;
  vh.reserve(m.positions.size());
  for (const glm::vec3& p : m.positions)
    vh.push_back(om.add_vertex(OMesh::Point(p.x, p.y, p.z)));
  for (size_t t = 0; t < m.indices.size(); t += 3)
    if (!om.add_face(vh[m.indices[t]], vh[m.indices[t + 1]], vh[m.indices[t + 2]]).is_valid())
      throw std::runtime_error("scene: a surface is not manifold (OpenMesh refused a face)");
  return om;
}

Mesh fromOpenMesh(OMesh& om) {
  om.garbage_collection();
  Mesh m;
  m.positions.reserve(om.n_vertices());
  for (const auto& v : om.vertices()) {
    const OMesh::Point& p = om.point(v);
    m.positions.emplace_back(p[0], p[1], p[2]);
  }
  m.indices.reserve(om.n_faces() * 3);
  for (const auto& f : om.faces())
    for (const auto& v : f.vertices())
      m.indices.push_back(static_cast<uint32_t>(v.idx()));
  computeNormals(m);
  return m;
}

} // namespace

bool inRegion(PhantomObject o, uint8_t label) {
  if (o == PhantomObject::Linen)
    return label != kLabelAir;
  if (o == PhantomObject::Skin)
    return label != kLabelAir && label != labelOf(PhantomObject::Linen);
  return label == labelOf(o);
}

void checkVolume(const Volume& v, const std::string& file) {
  std::array<uint64_t, 256> count{};
  for (uint8_t l : v.labels)
    ++count[l];
  for (const PhantomObjectInfo& info : phantomObjects()) {
    const Segment* seg = nullptr;
    for (const Segment& s : v.segments)
      if (s.name == info.name)
        seg = &s;
    if (!seg)
      throw projection::InputError(
          file, 0, "labels", fmt::format("no label is named \"{}\" (a Table 1 object)", info.name));
    if (count[seg->label] == 0)
      throw projection::InputError(file, 0, fmt::format("label {} ({})", seg->label, info.name),
                                   "the label has no voxels");
  }
  // A region on the border: its surface would be open there.
  const ivec3 d = v.dims;
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i) {
        if (i != 0 && j != 0 && k != 0 && i != d.x - 1 && j != d.y - 1 && k != d.z - 1) {
          i = d.x - 2; // only the border
          continue;
        }
        const uint8_t l = v.labels[v.index(i, j, k)];
        if (l == kLabelAir)
          continue;
        std::string name = "label " + std::to_string(l);
        for (const Segment& s : v.segments)
          if (s.label == l)
            name += " (" + s.name + ")";
        throw projection::InputError(
            file, 0, name,
            fmt::format("the label reaches the border of the volume at voxel ({}, {}, {}): its "
                        "surface would be open there (leave a layer of air around the body)",
                        i, j, k));
      }
}

Mesh isoSurface(const Volume& v, PhantomObject o, int s) {
  // The region's box, with a margin for the smoothing and the contour.
  ivec3 lo(v.dims), hi(-1);
  for (int k = 0; k < v.dims.z; ++k)
    for (int j = 0; j < v.dims.y; ++j)
      for (int i = 0; i < v.dims.x; ++i)
        if (inRegion(o, v.labels[v.index(i, j, k)]))
          lo = glm::min(lo, ivec3(i, j, k)), hi = glm::max(hi, ivec3(i, j, k));
  if (hi.x < 0)
    throw std::runtime_error(
        fmt::format("scene: no voxels for {}", phantomObjects()[static_cast<size_t>(o)].name));
  constexpr int kMargin = 3;
  lo -= kMargin, hi += kMargin;
  const ivec3 n = hi - lo + 1;
  std::vector<float> field = maskOf(v, o, lo, n);
  gaussian(field, n, 0.7);
  ivec3 fine;
  field = upsample(field, n, s, fine);
  for (float& f : field)
    f = 0.5f - f; // inside negative, as a level set

  static const bool vdbReady = [] {
    openvdb::initialize();
    return true;
  }();
  (void)vdbReady;
  openvdb::FloatGrid grid(0.5f);
  const openvdb::CoordBBox box(openvdb::Coord(0, 0, 0),
                               openvdb::Coord(fine.x - 1, fine.y - 1, fine.z - 1));
  openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(box, field.data());
  openvdb::tools::copyFromDense(dense, grid, 0.0f);
  field = {};
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(grid, points, tris, quads, 0.0, 0.0);

  Mesh m;
  m.positions.reserve(points.size());
  for (const openvdb::Vec3s& p : points) {
    const glm::dvec4 idx(lo.x + double(p.x()) / s, lo.y + double(p.y()) / s,
                         lo.z + double(p.z()) / s, 1.0);
    m.positions.emplace_back(glm::dvec3(v.bodyFromIndex * idx));
  }
  m.indices.reserve(tris.size() * 3 + quads.size() * 6);
  for (const openvdb::Vec3I& t : tris)
    m.indices.insert(m.indices.end(), {t[0], t[1], t[2]});
  for (const openvdb::Vec4I& q : quads) {
    const auto d2 = [&](uint32_t a, uint32_t b) {
      const glm::vec3 e = m.positions[a] - m.positions[b];
      return glm::dot(e, e);
    };
    if (d2(q[0], q[2]) <= d2(q[1], q[3]))
      m.indices.insert(m.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
    else
      m.indices.insert(m.indices.end(), {q[0], q[1], q[3], q[1], q[2], q[3]});
  }
  if (signedVolume(m) < 0.0)
    for (size_t t = 0; t < m.indices.size(); t += 3)
      std::swap(m.indices[t + 1], m.indices[t + 2]);
  computeNormals(m);
  return m;
}

namespace {

// A binary module that takes no part in the choice and records every collapse taken.
template <class MeshT>
class ModRecordT : public OpenMesh::Decimater::ModBaseT<MeshT> {
public:
  DECIMATING_MODULE(ModRecordT, MeshT, Record);
  explicit ModRecordT(MeshT& mesh) : Base(mesh, true) {}
  void postprocess_collapse(const CollapseInfo& ci) override {
    collapses.push_back({static_cast<uint32_t>(ci.v0.idx()), static_cast<uint32_t>(ci.v1.idx())});
  }
  std::vector<Collapse> collapses;
};

// The decimation of decimate() and recordChain(): quadric priority, normal flipping,
// normal deviation and aspect ratio, the strictest constraints first; where they stop
// short of the target (within 1 %), on from there with looser ones: normal deviation 60,
// 120, 180 degrees; triangles no longer than 8 times their height (needles make
// interpolated normals fragile), then 30, then any. With `record`, every collapse is
// recorded and no garbage collection runs (the indices stay the input's); without, the
// mesh is collected between stages (n_faces() counts deleted faces until then).
void decimateStaged(OMesh& om, uint64_t target, std::vector<Collapse>* record) {
  om.request_vertex_status();
  om.request_edge_status();
  om.request_face_status();
  om.request_face_normals();
  om.update_face_normals();
  OpenMesh::Decimater::DecimaterT<OMesh> dec(om);
  OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<OMesh>::Handle flipping;
  OpenMesh::Decimater::ModNormalDeviationT<OMesh>::Handle normalDeviation;
  OpenMesh::Decimater::ModAspectRatioT<OMesh>::Handle aspect;
  ModRecordT<OMesh>::Handle recorder;
  dec.add(quadric);
  dec.add(flipping);
  dec.add(normalDeviation);
  dec.add(aspect);
  if (record)
    dec.add(recorder);
  dec.module(quadric).unset_max_err();
  dec.module(flipping).set_max_normal_deviation(kMaxFlipDeg);
  dec.initialize();
  const size_t faces = om.n_faces();
  for (auto [deviation, ratio] : {std::pair(60.0f, 8.0f), {120.0f, 30.0f}, {180.0f, 1e6f}}) {
    dec.module(normalDeviation).set_normal_deviation(deviation);
    dec.module(aspect).set_aspect_ratio(ratio);
    dec.decimate_to_faces(0, target);
    size_t left = 0;
    if (record) {
      left = faces - std::min(faces, 2 * dec.module(recorder).collapses.size());
    } else {
      om.garbage_collection();
      left = om.n_faces();
    }
    if (left <= (record ? target : target + target / 100 + 1))
      break;
  }
  if (record)
    *record = std::move(dec.module(recorder).collapses);
}

} // namespace

Mesh decimate(const Mesh& mesh, uint64_t target) {
  if (target >= mesh.triangles())
    return mesh;
  OMesh om = toOpenMesh(mesh);
  decimateStaged(om, target, nullptr);
  return fromOpenMesh(om);
}

ProgressiveChain recordChain(const Mesh& mesh, uint64_t smallest) {
  const size_t faces = mesh.triangles();
  const size_t target = std::max<uint64_t>(smallest, 4);
  OMesh om = toOpenMesh(mesh);
  ProgressiveChain chain;
  chain.vertices = static_cast<uint32_t>(mesh.positions.size());
  chain.triangles = static_cast<uint32_t>(faces);
  decimateStaged(om, target, &chain.collapses);
  // A later stage counts the faces deleted by the earlier ones (OpenMesh counts them until
  // garbage collection) and goes further than asked: the prefix that reaches the target.
  chain.collapses.resize(
      std::min(chain.collapses.size(), (faces - std::min(faces, target) + 1) / 2));
  return chain;
}

Mesh subdivide(const Mesh& mesh, int steps) {
  OMesh om = toOpenMesh(mesh);
  OpenMesh::Subdivider::Uniform::LoopT<OMesh> loop;
  loop.attach(om);
  loop(static_cast<size_t>(steps));
  loop.detach();
  return fromOpenMesh(om);
}

} // namespace scene
