// The three photographs, the composite, and projective texture coordinates.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>
#include <tbb/parallel_for.h>

#include <projection/toml_fields.h>
#include <raster/draw.h>
#include <raster/framebuffer.h>
#include <raster/pipeline.h>
#include <raster/resolve.h>
#include <scene/photographs.h>

#include "anatomy.h"

namespace scene {
namespace {

using glm::dvec3;

// A smooth value noise in [0, 1] on a lattice of `cell` metres.
double valueNoise(dvec3 p, double cell, uint32_t seed) {
  const dvec3 q = p / cell, f0 = glm::floor(q), f = q - f0;
  const dvec3 w = f * f * (3.0 - 2.0 * f);
  auto h = [&](int x, int y, int z) {
    uint32_t v = uint32_t(x) * 0x8DA6B343u ^ uint32_t(y) * 0xD8163841u ^ uint32_t(z) * 0xCB1AB31Fu ^
                 seed * 0x9E3779B9u;
    v ^= v >> 13, v *= 0x5BD1E995u, v ^= v >> 15;
    return (v & 0xFFFFFF) / double(0xFFFFFF);
  };
  const int x = int(f0.x), y = int(f0.y), z = int(f0.z);
  double r = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int a = c & 1, b = (c >> 1) & 1, d = c >> 2;
    r += (a ? w.x : 1 - w.x) * (b ? w.y : 1 - w.y) * (d ? w.z : 1 - w.z) * h(x + a, y + b, z + d);
  }
  return r;
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

} // namespace

glm::dmat4 PhotoCamera::clipFromBody() const {
  const double aspect = double(rect.z) / double(rect.w);
  glm::dmat4 picture(1.0); // NDC: x right, y up; the shift in pixels, y down
  picture[0][0] = picture[1][1] = scale;
  picture[3][0] = 2.0 * shift.x / double(rect.z);
  picture[3][1] = -2.0 * shift.y / double(rect.w);
  return picture * glm::perspective(glm::radians(fovYDeg), aspect, 0.5, 10.0) *
         glm::lookAt(focal, focal + direction, up);
}

glm::dvec2 PhotoCamera::textureCoordinate(const glm::dvec3& p) const {
  return textureCoordinate(p, clipFromBody());
}

glm::dvec2 PhotoCamera::textureCoordinate(const glm::dvec3& p, const glm::dmat4& clip) const {
  const glm::dvec4 c = clip * glm::dvec4(p, 1.0);
  const glm::dvec2 ndc = glm::dvec2(c) / c.w;
  // Picture pixels from its bottom-left, then the composite's (rows bottom-up).
  const double x = rect.x + (ndc.x * 0.5 + 0.5) * rect.z;
  const double yFromTop = rect.y + (0.5 - ndc.y * 0.5) * rect.w;
  return {x / kCompositeSize, 1.0 - yFromTop / kCompositeSize};
}

const std::array<PhotoCamera, kPhotoViews>& photoCameras() {
  // The body spans y in [-0.55, 0.54], x in [-0.2, 0.2], z in [-0.02, 0.22]; the
  // pictures are 1024 high, the frontal 448 wide, the lateral ones 288.
  constexpr double kDistance = 2.2;
  static const std::array<PhotoCamera, kPhotoViews> cameras = {{
      {"frontal", {0.0, -0.005, 2.3}, {0, 0, -1}, {0, 1, 0}, 29.0, {0, 0, 448, 1024}},
      {"left", {kDistance, -0.005, 0.10}, {-1, 0, 0}, {0, 1, 0}, 29.0, {448, 0, 288, 1024}},
      {"right", {-kDistance, -0.005, 0.10}, {1, 0, 0}, {0, 1, 0}, 29.0, {736, 0, 288, 1024}},
  }};
  return cameras;
}

std::string camerasToml(const std::array<PhotoCamera, kPhotoViews>& cameras) {
  std::string s = "# The cameras of the three photographs (rtb phantom; docs/scene.md).\n"
                  "# Body frame, metres: x to the body's left, y to the head, z to its front.\n"
                  "# rect: [x, y, width, height] of the picture in photographs.png, pixels\n"
                  "# from its top-left corner; field of view vertical, degrees.\n";
  s += fmt::format("composite_size = {}\n", kCompositeSize);
  s += fmt::format("background = [{}, {}, {}]\n", kPhotoBackground.r, kPhotoBackground.g,
                   kPhotoBackground.b);
  for (const PhotoCamera& c : cameras) {
    auto v = [](const dvec3& a) { return fmt::format("[{}, {}, {}]", a.x, a.y, a.z); };
    s += fmt::format("\n[[view]]\nname = \"{}\"\nfocal_point = {}\ndirection = {}\nup = {}\n"
                     "fov_y_deg = {}\nrect = [{}, {}, {}, {}]\nshift_px = [{}, {}]\nscale = {}\n",
                     c.name, v(c.focal), v(c.direction), v(c.up), c.fovYDeg, c.rect.x, c.rect.y,
                     c.rect.z, c.rect.w, c.shift.x, c.shift.y, c.scale);
  }
  return s;
}

std::array<PhotoCamera, kPhotoViews> parseCameras(std::string_view text, const std::string& file) {
  using projection::TomlFields;
  projection::FieldLines lines;
  const toml::table root = projection::parseToml(text, file);
  TomlFields top(file, lines, root, "");
  top.allowOnly({"composite_size", "background", "view"});
  if (const auto n = top.optionalInteger("composite_size", 1, 1 << 20); n && *n != kCompositeSize)
    top.fail(*top.find("composite_size", true), "composite_size",
             fmt::format("is {}, but the photographs are {} pixels a side", *n, kCompositeSize));
  const toml::node* views = top.find("view", true);
  const toml::array* list = views->as_array();
  if (list == nullptr || list->size() != kPhotoViews || !list->is_array_of_tables())
    top.fail(*views, "view", "must be three [[view]] tables: frontal, left, right");
  std::array<PhotoCamera, kPhotoViews> cams;
  for (int k = 0; k < kPhotoViews; ++k) {
    const std::string name = fmt::format("view[{}]", k);
    TomlFields v(file, lines, *(*list)[size_t(k)].as_table(), name);
    v.allowOnly(
        {"name", "focal_point", "direction", "up", "fov_y_deg", "rect", "shift_px", "scale"});
    PhotoCamera& c = cams[size_t(k)];
    c.name = v.optionalString("name").value_or("");
    if (c.name != photoCameras()[size_t(k)].name)
      v.fail(v.find("name", false) ? *v.find("name", false) : *(*list)[size_t(k)].as_table(),
             name + ".name",
             fmt::format("must be \"{}\" (the views are frontal, left, right, in that order)",
                         photoCameras()[size_t(k)].name));
    c.focal = v.vec3("focal_point");
    c.direction = v.vec3("direction");
    c.up = v.vec3("up");
    if (glm::length(c.direction) < 1e-9)
      v.fail(*v.find("direction", true), name + ".direction", "must not be zero");
    if (glm::length(glm::cross(c.direction, c.up)) <
        1e-6 * glm::length(c.direction) * glm::length(c.up))
      v.fail(*v.find("up", true), name + ".up", "must not be zero or along the direction");
    c.fovYDeg = v.numberIn("fov_y_deg", 1.0, 170.0, 0.0);
    if (c.fovYDeg == 0.0)
      v.fail(*v.find("fov_y_deg", true), name + ".fov_y_deg", "is required");
    const toml::node* rect = v.find("rect", true);
    const toml::array* r = rect->as_array();
    if (r == nullptr || r->size() != 4)
      v.fail(*rect, name + ".rect", "must be [x, y, width, height], integers");
    for (int i = 0; i < 4; ++i) {
      const auto e = (*r)[size_t(i)].value<int64_t>();
      if (!e || !(*r)[size_t(i)].is_integer() || *e < (i < 2 ? 0 : 1) || *e > kCompositeSize)
        v.fail(
            *rect, name + ".rect",
            fmt::format("must be [x, y, width, height], integers within [0, {}]", kCompositeSize));
      c.rect[i] = int(*e);
    }
    if (c.rect.x + c.rect.z > kCompositeSize || c.rect.y + c.rect.w > kCompositeSize)
      v.fail(*rect, name + ".rect",
             fmt::format("[{}, {}, {}, {}] does not fit the {} x {} composite", c.rect.x, c.rect.y,
                         c.rect.z, c.rect.w, kCompositeSize, kCompositeSize));
    c.shift = v.optionalVec2("shift_px").value_or(glm::dvec2(0.0));
    if (std::abs(c.shift.x) > kCompositeSize || std::abs(c.shift.y) > kCompositeSize)
      v.fail(*v.find("shift_px", true), name + ".shift_px",
             fmt::format("must be within {} pixels", kCompositeSize));
    c.scale = v.numberIn("scale", 0.1, 10.0, 1.0);
  }
  return cams;
}

std::array<PhotoCamera, kPhotoViews> loadCameras(const std::string& path) {
  return parseCameras(projection::readTextFile(path, "camera file"), path);
}

glm::dvec3 linenAlbedo(const glm::dvec3& p) {
  const LinenBands b = linenBands(p);
  // Aged linen, browner where the layers are thicker.
  dvec3 c = glm::mix(dvec3(0.80, 0.72, 0.56), dvec3(0.70, 0.58, 0.42), (b.layers - 2) / 2.0);
  // The weave: threads 2.5 mm apart along and across the band.
  const double around = std::atan2(p.z - 0.07, p.x) * 0.12;
  const double warp = std::abs(std::sin(glm::pi<double>() * b.along / 0.0025));
  const double weft = std::abs(std::sin(glm::pi<double>() * around / 0.0025));
  const bool over = (int(std::floor(b.along / 0.0025)) + int(std::floor(around / 0.0025))) % 2 == 0;
  c *= 0.86 + 0.14 * (over ? warp : weft);
  // The outer band's edges: a dark line 2 mm wide.
  c *= 0.62 + 0.38 * smoothstep(0.0004, 0.0022, b.edge);
  // Resin stains: large patches, and speckle.
  const double stain =
      smoothstep(0.55, 0.80, valueNoise(p, 0.07, 7) * 0.7 + valueNoise(p, 0.02, 9) * 0.3);
  c = glm::mix(c, dvec3(0.42, 0.30, 0.17), 0.65 * stain);
  // The face, soaked darker.
  const double face = std::max(0.0, 1.0 - glm::length(p - dvec3(0, 0.40, 0.19)) / 0.08);
  c = glm::mix(c, dvec3(0.50, 0.38, 0.25), 0.5 * face);
  return glm::clamp(c, 0.0, 1.0);
}

namespace {

// Rounds of padding within a picture's rectangle (composite rows bottom-up).
void padGutter(std::vector<uint32_t>& composite, const glm::ivec4& rect, uint32_t backdrop,
               int rounds) {
  const int x0 = rect.x, x1 = rect.x + rect.z;
  const int r0 = kCompositeSize - rect.y - rect.w, r1 = kCompositeSize - rect.y; // rows
  std::vector<std::pair<size_t, uint32_t>> fill;
  for (int round = 0; round < rounds; ++round) {
    fill.clear();
    for (int r = r0; r < r1; ++r)
      for (int x = x0; x < x1; ++x) {
        const size_t at = size_t(r) * kCompositeSize + x;
        if (composite[at] != backdrop)
          continue;
        int sum[3] = {0, 0, 0}, n = 0;
        for (int dr = -1; dr <= 1; ++dr)
          for (int dx = -1; dx <= 1; ++dx) {
            const int rr = r + dr, xx = x + dx;
            if (rr < r0 || rr >= r1 || xx < x0 || xx >= x1)
              continue;
            const uint32_t c = composite[size_t(rr) * kCompositeSize + xx];
            if (c == backdrop)
              continue;
            for (int k = 0; k < 3; ++k)
              sum[k] += int((c >> (8 * k)) & 0xFF);
            ++n;
          }
        if (n > 0)
          fill.emplace_back(at, raster::packRgba8(uint8_t((sum[0] + n / 2) / n),
                                                  uint8_t((sum[1] + n / 2) / n),
                                                  uint8_t((sum[2] + n / 2) / n), 255));
      }
    for (const auto& [at, c] : fill)
      composite[at] = c;
  }
}

} // namespace

std::vector<uint32_t> takePhotographs(const Mesh& mesh,
                                      const std::array<PhotoCamera, kPhotoViews>& cameras,
                                      int gutter, std::vector<uint8_t>* silhouettes) {
  const uint32_t backdrop =
      raster::packRgba8(kPhotoBackground.r, kPhotoBackground.g, kPhotoBackground.b, 255);
  std::vector<uint32_t> composite(size_t(kCompositeSize) * kCompositeSize, backdrop);
  raster::Rasterizer rz;
  for (const PhotoCamera& cam : cameras) {
    const int w = cam.rect.z, h = cam.rect.w;
    raster::Framebuffer fb(w, h);
    raster::DrawCall d;
    d.positions = mesh.positions;
    d.indices = mesh.indices;
    d.clipFromObject = cam.clipFromBody();
    d.state.cullBackFaces = true;
    rz.draw(fb, {&d, 1}, raster::ClearValues{});
    const std::vector<uint32_t> prim = raster::resolvePrimitive(fb); // rows bottom-up
    const dvec3 fwd = glm::normalize(cam.direction);
    const dvec3 right = glm::normalize(glm::cross(fwd, cam.up)), up = glm::cross(right, fwd);
    const double ty = std::tan(glm::radians(cam.fovYDeg) / 2), tx = ty * w / h;
    const dvec3 light = glm::normalize(-fwd + 0.45 * up - 0.35 * right);
    tbb::parallel_for(0, h, [&](int y) {
      for (int x = 0; x < w; ++x) {
        const uint32_t t = prim[size_t(y) * w + x];
        if (t == raster::kNoPrimitive)
          continue;
        const dvec3 ray = glm::normalize(fwd + ((x + 0.5) / w * 2 - 1) * tx * right +
                                         ((y + 0.5) / h * 2 - 1) * ty * up);
        const uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1],
                       i2 = mesh.indices[3 * t + 2];
        const dvec3 a(mesh.positions[i0]), b(mesh.positions[i1]), c(mesh.positions[i2]);
        // Where the ray meets the triangle's plane, and its barycentrics there.
        const dvec3 n = glm::cross(b - a, c - a);
        const double along = glm::dot(n, a - cam.focal) / glm::dot(n, ray);
        const dvec3 q = cam.focal + along * ray;
        const double area = glm::dot(n, n);
        double u = glm::dot(glm::cross(c - b, q - b), n) / area;
        double v = glm::dot(glm::cross(a - c, q - c), n) / area;
        u = std::clamp(u, 0.0, 1.0), v = std::clamp(v, 0.0, 1.0 - u);
        const dvec3 normal =
            glm::normalize(u * dvec3(mesh.normals[i0]) + v * dvec3(mesh.normals[i1]) +
                           (1 - u - v) * dvec3(mesh.normals[i2]));
        const dvec3 col = linenAlbedo(q) * (0.30 + 0.70 * std::max(0.0, glm::dot(normal, light)));
        auto ch = [](double l) { // linear to sRGB, 8 bits
          const double s = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055;
          return static_cast<uint32_t>(std::lround(std::clamp(s, 0.0, 1.0) * 255));
        };
        const int row = kCompositeSize - 1 - (cam.rect.y + (h - 1 - y)); // bottom-up
        composite[size_t(row) * kCompositeSize + cam.rect.x + x] =
            raster::packRgba8(ch(col.r), ch(col.g), ch(col.b), 255);
      }
    });
  }
  if (silhouettes) {
    silhouettes->resize(composite.size());
    for (size_t k = 0; k < composite.size(); ++k)
      (*silhouettes)[k] = composite[k] != backdrop;
  }
  for (const PhotoCamera& cam : cameras)
    padGutter(composite, cam.rect, backdrop, gutter);
  return composite;
}

TexturedMesh projectTexture(const Mesh& mesh, const std::array<PhotoCamera, kPhotoViews>& cameras) {
  TexturedMesh out;
  out.view.resize(mesh.triangles());
  std::map<std::pair<uint32_t, uint8_t>, uint32_t> copies; // (vertex, view) -> new vertex
  std::array<glm::dmat4, kPhotoViews> clip;
  for (int v = 0; v < kPhotoViews; ++v)
    clip[v] = cameras[v].clipFromBody();
  for (size_t t = 0; t < mesh.triangles(); ++t) {
    const uint32_t* idx = &mesh.indices[3 * t];
    const dvec3 a(mesh.positions[idx[0]]), b(mesh.positions[idx[1]]), c(mesh.positions[idx[2]]);
    const dvec3 n = glm::cross(b - a, c - a), centre = (a + b + c) / 3.0;
    uint8_t best = 0;
    double bestDot = -1e300;
    for (int v = 0; v < kPhotoViews; ++v) {
      const double d = glm::dot(n, glm::normalize(cameras[v].focal - centre));
      if (d > bestDot)
        bestDot = d, best = static_cast<uint8_t>(v);
    }
    out.view[t] = best;
    for (int k = 0; k < 3; ++k) {
      auto [it, added] = copies.try_emplace({idx[k], best}, uint32_t(out.mesh.positions.size()));
      if (added) {
        out.mesh.positions.push_back(mesh.positions[idx[k]]);
        out.mesh.normals.push_back(mesh.normals[idx[k]]);
        out.source.push_back(idx[k]);
        out.uvs.push_back(
            glm::vec2(cameras[best].textureCoordinate(dvec3(mesh.positions[idx[k]]), clip[best])));
      }
      out.mesh.indices.push_back(it->second);
    }
  }
  return out;
}

} // namespace scene
