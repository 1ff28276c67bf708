#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <fmt/format.h>

#include <projection/errors.h>
#include <projection/viewing.h>

namespace projection {
namespace {

bool finite(const dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void requireFinite(const dvec3& v, const char* field) {
  if (!finite(v))
    throw SetupError(field, "must be finite");
}

void requireFinite(double v, const char* field) {
  if (!std::isfinite(v))
    throw SetupError(field, "must be finite");
}

} // namespace

dmat4 frustumMatrix(double l, double r, double b, double t, double n, double f) {
  return mat4FromRows(dvec4(2.0 * n / (r - l), 0.0, (r + l) / (r - l), 0.0),
                      dvec4(0.0, 2.0 * n / (t - b), (t + b) / (t - b), 0.0),
                      dvec4(0.0, 0.0, -(f + n) / (f - n), -2.0 * f * n / (f - n)),
                      dvec4(0.0, 0.0, -1.0, 0.0));
}

Viewing computeViewing(const ViewingInput& in) {
  const Window& w = in.window;
  requireFinite(w.centre, "window.centre");
  requireFinite(w.normal, "window.normal");
  requireFinite(w.up, "window.up");
  requireFinite(w.width, "window.width");
  requireFinite(w.height, "window.height");
  requireFinite(in.eye, "viewer.eye");
  requireFinite(in.farDistance, "frustum.far");
  if (w.width <= 0.0)
    throw SetupError("window.width", fmt::format("must be > 0 (got {})", w.width));
  if (w.height <= 0.0)
    throw SetupError("window.height", fmt::format("must be > 0 (got {})", w.height));
  for (const auto& [field, side] :
       {std::pair{"window.width", w.width}, {"window.height", w.height}})
    if (side < kMinWindowSide)
      throw SetupError(field,
                       fmt::format("must be at least {:g} m (got {:g})", kMinWindowSide, side));
  if (std::max(w.width, w.height) > kMaxWindowAspect * std::min(w.width, w.height))
    throw SetupError(w.width < w.height ? "window.width" : "window.height",
                     fmt::format("the window's sides must be within a factor of {:g} of each other "
                                 "(width {:g} m, height {:g} m)",
                                 kMaxWindowAspect, w.width, w.height));
  if (glm::length(w.normal) == 0.0)
    throw SetupError("window.normal", "must not be the zero vector");
  if (glm::length(w.up) == 0.0)
    throw SetupError("window.up", "must not be the zero vector");

  Viewing v;
  v.C = w.centre;
  v.n = glm::normalize(w.normal);
  v.u = glm::normalize(w.up);
  const double cosUpNormal = glm::dot(v.u, v.n);
  if (std::abs(cosUpNormal) > kMaxUpNormalCosine)
    throw SetupError("window.up",
                     fmt::format("must be perpendicular to window.normal (cosine of the angle "
                                 "between them is {:.3g}; at most {:g} allowed)",
                                 cosUpNormal, kMaxUpNormalCosine));
  v.h = glm::cross(v.u, v.n); // h = u x n (unit, since u and n are unit and perpendicular)
  v.width = w.width;
  v.height = w.height;
  v.VP = in.eye;

  v.d = glm::dot(v.VP - v.C, v.n); // d = (VP - C) . n
  if (!(v.d > kMinEyeDistance))
    throw SetupError("viewer.eye",
                     fmt::format("must be in front of the window plane (d = (VP - C) . n = {:.6g} "
                                 "m; must be > {:g} m)",
                                 v.d, kMinEyeDistance));
  if (!(in.farDistance > 0.0))
    throw SetupError("frustum.far", fmt::format("must be > 0 (got {})", in.farDistance));

  if (std::min(w.width, w.height) < kMinWindowAngle * v.d)
    throw SetupError(w.width < w.height ? "window.width" : "window.height",
                     fmt::format("the window is too small for the eye's distance: each side must "
                                 "be at least {:g} d = {:.3g} m (width {:g} m, height {:g} m)",
                                 kMinWindowAngle, kMinWindowAngle * v.d, w.width, w.height));

  v.P = v.VP - v.d * v.n; // P = VP - d n
  const dvec3 halfH = 0.5 * v.width * v.h;
  const dvec3 halfU = 0.5 * v.height * v.u;
  v.C1 = v.C - halfH - halfU; // lower left
  v.C2 = v.C + halfH - halfU; // lower right
  v.C3 = v.C - halfH + halfU; // upper left

  v.left = glm::dot(v.C1 - v.P, v.h);
  v.bottom = glm::dot(v.C1 - v.P, v.u);
  v.top = glm::dot(v.C3 - v.P, v.u);
  v.right = glm::dot(v.C2 - v.P, v.h);

  v.far = v.d + in.farDistance;
  if (in.nearDistance) {
    const double nearDistance = *in.nearDistance;
    requireFinite(nearDistance, "frustum.near");
    if (!(nearDistance > 0.0) || !(nearDistance < v.far))
      throw SetupError("frustum.near", fmt::format("must be > 0 and < d + far = {:.6g} m (got {})",
                                                   v.far, nearDistance));
    v.near = nearDistance;
    v.explicitNear = true;
  } else {
    v.near = v.d; // the paper: the near plane is the window plane
  }
  const char* depthField = v.explicitNear ? "frustum.near" : "frustum.far";
  if ((v.far - v.near) < kMinDepthRange * v.far)
    throw SetupError(depthField,
                     fmt::format("the depth range is degenerate: (far - near) / far = {:.3g} must "
                                 "be at least {:g} (near {:.6g} m, far {:.6g} m)",
                                 (v.far - v.near) / v.far, kMinDepthRange, v.near, v.far));
  if (v.far > kMaxFarOverNear * v.near)
    throw SetupError(v.explicitNear ? "frustum.near" : "viewer.eye",
                     fmt::format("far / near = {:.3g} must be at most {:g} (near {:.6g} m, far "
                                 "{:.6g} m)",
                                 v.far / v.near, kMaxFarOverNear, v.near, v.far));
  // glFrustum takes the borders at the near distance: the same pyramid, scaled.
  const double s = v.near / v.d;
  v.nearLeft = v.left * s;
  v.nearRight = v.right * s;
  v.nearBottom = v.bottom * s;
  v.nearTop = v.top * s;

  // T = [h u n VP; 0 0 0 1]^-1. The upper 3x3 is orthonormal, so the inverse is its
  // transpose with the translation -R^T VP.
  v.viewFromWorld = mat4FromRows(dvec4(v.h, -glm::dot(v.h, v.VP)), dvec4(v.u, -glm::dot(v.u, v.VP)),
                                 dvec4(v.n, -glm::dot(v.n, v.VP)), dvec4(0.0, 0.0, 0.0, 1.0));
  v.clipFromView = frustumMatrix(v.nearLeft, v.nearRight, v.nearBottom, v.nearTop, v.near, v.far);
  for (int c = 0; c < 4; ++c) // cannot fail within the bounds above; a last guard
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(v.clipFromView[c][r]) || !std::isfinite(v.viewFromWorld[c][r]))
        throw SetupError(depthField, "the frustum matrix is not finite");
  return v;
}

} // namespace projection
