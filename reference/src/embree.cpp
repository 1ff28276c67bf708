#include <cmath>
#include <limits>
#include <stdexcept>

#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <reference/embree.h>

#include "compose.h"
#include "shading.h"

namespace reference {

std::string embreeVersion() {
  return fmt::format("{}.{}.{}", RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH);
}

namespace {

using glm::dmat4;
using glm::dvec2;
using glm::dvec3;
using glm::dvec4;

// One item as the ray caster holds it: world-space triangles in double (for the exact
// hit) and the item's clip planes in world space.
struct Layer {
  const scene::FrameItem* item = nullptr;
  std::vector<dvec3> world;
  std::vector<dvec4> planes; // world space, keep dot >= 0
  dmat4 clipFromObject{1.0};
};

void check(RTCDevice dev, const char* what) {
  const RTCError e = rtcGetDeviceError(dev);
  if (e != RTC_ERROR_NONE)
    throw std::runtime_error(fmt::format("Embree: {} failed (error {})", what, int(e)));
}

// Rejects hits on the clipped side of the item's planes.
void clipFilter(const RTCFilterFunctionNArguments* args) {
  const Layer& layer = *static_cast<const Layer*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1)
      continue;
    RTCRayN* r = args->ray;
    const unsigned N = args->N;
    const double t = RTCRayN_tfar(r, N, i);
    const dvec3 o(RTCRayN_org_x(r, N, i), RTCRayN_org_y(r, N, i), RTCRayN_org_z(r, N, i));
    const dvec3 d(RTCRayN_dir_x(r, N, i), RTCRayN_dir_y(r, N, i), RTCRayN_dir_z(r, N, i));
    const dvec4 p(o + t * d, 1.0);
    for (const dvec4& pl : layer.planes)
      if (glm::dot(pl, p) < 0) {
        args->valid[i] = 0;
        break;
      }
  }
}

} // namespace

struct EmbreeCaster::Impl {
  Impl(const scene::FrameSpec& f, int threads) : frame_(f), threads_(threads) {
    const std::string config = threads > 0 ? fmt::format("threads={}", threads) : "";
    device_ = rtcNewDevice(config.c_str());
    if (!device_)
      throw std::runtime_error("Embree: rtcNewDevice failed");
    for (const scene::FrameItem& it : f.items) {
      Layer l;
      l.item = &it;
      l.clipFromObject = clipFromWorld_ * it.worldFromObject;
      for (const glm::vec3& p : it.mesh->positions)
        l.world.push_back(dvec3(it.worldFromObject * dvec4(dvec3(p), 1.0)));
      const dmat4 objectFromWorld = glm::inverse(it.worldFromObject);
      for (const dvec4& pl : it.planes)
        l.planes.push_back(pl * objectFromWorld); // row vector times the inverse
      layers_.push_back(std::move(l));
    }
    front_ = build(false);
    back_ = build(true);
  }
  ~Impl() {
    rtcReleaseScene(front_);
    rtcReleaseScene(back_);
    rtcReleaseDevice(device_);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  Image render() const;

private:
  RTCScene build(bool background) {
    RTCScene s = rtcNewScene(device_);
    rtcSetSceneFlags(s, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
    for (unsigned g = 0; g < layers_.size(); ++g) {
      const Layer& l = layers_[g];
      if (l.item->background != background || l.item->blend != raster::Blend::None)
        continue; // blended items (particles) are not surfaces: ids and depth are the opaque
                  // items'
      RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
      float* v = static_cast<float*>(rtcSetNewGeometryBuffer(
          geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), l.world.size()));
      for (size_t k = 0; k < l.world.size(); ++k)
        for (int c = 0; c < 3; ++c)
          v[3 * k + c] = static_cast<float>(l.world[k][c]);
      const std::vector<uint32_t>& I = l.item->mesh->indices;
      auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
          geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), I.size() / 3));
      std::copy(I.begin(), I.end(), idx);
      rtcSetGeometryUserData(geom, const_cast<Layer*>(&l));
      if (!l.planes.empty())
        rtcSetGeometryIntersectFilterFunction(geom, clipFilter);
      rtcCommitGeometry(geom);
      rtcAttachGeometryByID(s, geom, g);
      rtcReleaseGeometry(geom);
    }
    rtcCommitScene(s);
    check(device_, "building the scene");
    return s;
  }

  const scene::FrameSpec& frame_;
  int threads_ = 0;
  dmat4 clipFromWorld_ = detail::clipFromWorld(frame_.site);
  RTCDevice device_ = nullptr;
  std::vector<Layer> layers_;
  RTCScene front_ = nullptr, back_ = nullptr;
};

namespace {

// Perspective-correct barycentrics and their derivatives per pixel, in the window, for a
// triangle of clip-space vertices c[0..2] (the 2D homogeneous form: q = M^-1 (sx, sy, 1)
// with M's columns (x, y, w) of the vertices; b = q / sum q).
struct BaryDerivatives {
  dvec3 dx{0.0}, dy{0.0};
};
BaryDerivatives baryDerivatives(const dvec4 c[3], dvec2 ndc, int W, int H) {
  const glm::dmat3 M(dvec3(c[0].x, c[0].y, c[0].w), dvec3(c[1].x, c[1].y, c[1].w),
                     dvec3(c[2].x, c[2].y, c[2].w));
  const glm::dmat3 Mi = glm::inverse(M);
  const dvec3 q = Mi * dvec3(ndc, 1.0);
  const double S = q.x + q.y + q.z;
  BaryDerivatives d;
  for (int axis = 0; axis < 2; ++axis) {
    const dvec3 dq = Mi[axis] * (axis == 0 ? 2.0 / W : 2.0 / H); // column: d q / d ndc
    const double dS = dq.x + dq.y + dq.z;
    const dvec3 db = (dq * S - q * dS) / (S * S);
    (axis == 0 ? d.dx : d.dy) = db;
  }
  return d;
}

} // namespace

Image EmbreeCaster::Impl::render() const {
  const scene::FrameSpec& f = frame_;
  const dmat4& clipFromWorld = clipFromWorld_;
  const dmat4 worldFromClip = glm::inverse(clipFromWorld);
  const int W = f.width, H = f.height;
  Image img(W, H);
  img.renderer = fmt::format("Embree {} (robust, one ray per pixel centre)", embreeVersion());
  tbb::task_arena arena(threads_ > 0 ? threads_ : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(0, H, [&](int y) {
      for (int x = 0; x < W; ++x) {
        const dvec2 ndc(2.0 * (x + 0.5) / W - 1.0, 2.0 * (y + 0.5) / H - 1.0);
        // The pixel's line in the clip volume: NDC z from -1 (near) to +1 (far). Under a
        // keystone the far end may lie at or beyond infinity (w' = 0 inside the volume);
        // the ray then runs from the near point to infinity.
        const dvec4 a = worldFromClip * dvec4(ndc, -1.0, 1.0);
        const dvec4 b = worldFromClip * dvec4(ndc, 1.0, 1.0);
        const dvec4 B = worldFromClip[2]; // d/dz of the homogeneous point
        const dvec3 org = dvec3(a) / a.w;
        const bool finiteFar = b.w * a.w > 0;
        // Without a finite far end: the direction in which z grows, d/dz (xyz / w) at z = -1.
        const dvec3 dir = finiteFar ? dvec3(b) / b.w - org : (dvec3(B) * a.w - dvec3(a) * B.w);
        const float tfar = finiteFar ? 1.0f : std::numeric_limits<float>::infinity();
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh{};
        auto trace = [&](RTCScene scene) {
          rh.ray.org_x = static_cast<float>(org.x);
          rh.ray.org_y = static_cast<float>(org.y);
          rh.ray.org_z = static_cast<float>(org.z);
          rh.ray.dir_x = static_cast<float>(dir.x);
          rh.ray.dir_y = static_cast<float>(dir.y);
          rh.ray.dir_z = static_cast<float>(dir.z);
          rh.ray.tnear = 0.0f;
          rh.ray.tfar = tfar;
          rh.ray.mask = 0xFFFFFFFFu;
          rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
          rtcIntersect1(scene, &ctx, &rh);
          return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        };
        if (!trace(front_) && !trace(back_))
          continue;
        const Layer& l = layers_[rh.hit.geomID];
        const scene::FrameItem& it = *l.item;
        const uint32_t* tri = &it.mesh->indices[3 * static_cast<size_t>(rh.hit.primID)];
        // The hit again, in double: the ray against the triangle's plane.
        const dvec3 p0 = l.world[tri[0]], p1 = l.world[tri[1]], p2 = l.world[tri[2]];
        const dvec3 e1 = p1 - p0, e2 = p2 - p0, nrm = glm::cross(e1, e2);
        const double denom = glm::dot(nrm, dir);
        double t = denom != 0 ? glm::dot(nrm, p0 - org) / denom : double(rh.ray.tfar);
        const dvec3 hit = org + t * dir;
        // Barycentrics of the hit.
        const double n2 = glm::dot(nrm, nrm);
        const double b1 = n2 > 0 ? glm::dot(glm::cross(hit - p0, e2), nrm) / n2 : double(rh.hit.u);
        const double b2 = n2 > 0 ? glm::dot(glm::cross(e1, hit - p0), nrm) / n2 : double(rh.hit.v);
        const double b0 = 1.0 - b1 - b2;
        const size_t i = img.index(x, y);
        img.prim[i] = it.primitiveBase + rh.hit.primID;
        if (!it.background) {
          const dvec4 c = clipFromWorld * dvec4(hit, 1.0);
          img.depth[i] = static_cast<float>((c.z / c.w + 1.0) * 0.5);
        }
        // The shading at the hit.
        dvec4 rgba = dvec4(it.color) * 255.0;
        if (it.shading == raster::Shading::Textured && it.uvs) {
          const std::vector<glm::vec2>& uv = *it.uvs;
          const dvec2 t0(uv[tri[0]]), t1(uv[tri[1]]), t2(uv[tri[2]]);
          const dvec2 st = b0 * t0 + b1 * t1 + b2 * t2;
          const std::vector<glm::vec3>& P = it.mesh->positions;
          const dvec4 cv[3] = {l.clipFromObject * dvec4(dvec3(P[tri[0]]), 1.0),
                               l.clipFromObject * dvec4(dvec3(P[tri[1]]), 1.0),
                               l.clipFromObject * dvec4(dvec3(P[tri[2]]), 1.0)};
          const BaryDerivatives d = baryDerivatives(cv, ndc, W, H);
          const raster::Texture& tex = *f.texture;
          const double Wt = tex.levels[0].width, Ht = tex.levels[0].height;
          double rho2 = 0.0;
          for (const dvec3& db : {d.dx, d.dy}) {
            const double du = (db[0] * t0.x + db[1] * t1.x + db[2] * t2.x) * Wt;
            const double dv = (db[0] * t0.y + db[1] * t1.y + db[2] * t2.y) * Ht;
            rho2 = std::max(rho2, du * du + dv * dv);
          }
          rgba *= detail::sample(tex, st.x, st.y, rho2) / 255.0;
        }
        if (it.shading != raster::Shading::Flat && !it.mesh->normals.empty()) {
          const std::vector<glm::vec3>& N = it.mesh->normals;
          const dvec3 n = b0 * dvec3(N[tri[0]]) + b1 * dvec3(N[tri[1]]) + b2 * dvec3(N[tri[2]]);
          const double k = detail::lambert(n, glm::normalize(it.lightObject), f.ambient);
          rgba = dvec4(dvec3(rgba) * k, rgba.a);
        }
        if (f.colorWrites)
          img.color[i] = detail::pack(rgba);
      }
    });
  });
  return img;
}

EmbreeCaster::EmbreeCaster(const scene::FrameSpec& frame, int threads)
    : impl_(std::make_unique<Impl>(frame, threads)) {}
EmbreeCaster::~EmbreeCaster() = default;
Image EmbreeCaster::render() const {
  return impl_->render();
}

Image renderEmbree(const scene::FrameSpec& frame) {
  return EmbreeCaster(frame).render();
}

} // namespace reference
