#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include <projection/errors.h>
#include <projection/projector.h>

namespace projection {
namespace {

bool finite(const dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

double degrees(double radians) {
  return radians * 180.0 / std::numbers::pi;
}

} // namespace

ProjectorModel::ProjectorModel(const Projector& p) : p_(p) {
  if (!finite(p.position))
    throw SetupError("projector.position", "must be finite");
  if (!finite(p.lookAt))
    throw SetupError("projector.look_at", "must be finite");
  if (!finite(p.upHint))
    throw SetupError("projector.up_hint", "must be finite");
  if (!(p.throwRatio >= kMinThrowRatio && p.throwRatio <= kMaxThrowRatio))
    throw SetupError("projector.throw_ratio",
                     fmt::format("must be within [{:g}, {:g}] (got {:g})", kMinThrowRatio,
                                 kMaxThrowRatio, p.throwRatio));
  if (!std::isfinite(p.lensShift.x) || !std::isfinite(p.lensShift.y))
    throw SetupError("projector.lens_shift", "must be finite");
  if (p.resolution.x < 1 || p.resolution.y < 1 || p.resolution.x > kMaxResolution ||
      p.resolution.y > kMaxResolution)
    throw SetupError("projector.resolution",
                     fmt::format("must be within [1, {}] on both axes (got [{}, {}])",
                                 kMaxResolution, p.resolution.x, p.resolution.y));
  const dvec3 towards = p.lookAt - p.position;
  if (glm::length(towards) == 0.0)
    throw SetupError("projector.look_at", "must differ from projector.position");
  axis_ = glm::normalize(towards);
  if (glm::length(p.upHint) == 0.0)
    throw SetupError("projector.up_hint", "must not be the zero vector");
  const dvec3 side = glm::cross(axis_, glm::normalize(p.upHint));
  if (glm::length(side) < 1e-9)
    throw SetupError("projector.up_hint", "must not be parallel to the optical axis");
  right_ = glm::normalize(side);
  up_ = glm::cross(right_, axis_);
  aspect_ = static_cast<double>(p.resolution.y) / static_cast<double>(p.resolution.x);
}

dvec2 ProjectorModel::pixelToNdc(const dvec2& pixel) const {
  return dvec2(2.0 * pixel.x / p_.resolution.x - 1.0, 2.0 * pixel.y / p_.resolution.y - 1.0);
}

dvec2 ProjectorModel::ndcToPixel(const dvec2& ndc) const {
  return dvec2((ndc.x + 1.0) * 0.5 * p_.resolution.x, (ndc.y + 1.0) * 0.5 * p_.resolution.y);
}

dvec3 ProjectorModel::rayDirection(const dvec2& ndc) const {
  const double sx = (0.5 * ndc.x + p_.lensShift.x) / p_.throwRatio;
  const double sy = (0.5 * ndc.y + p_.lensShift.y) * aspect_ / p_.throwRatio;
  return axis_ + sx * right_ + sy * up_;
}

std::optional<dvec3> ProjectorModel::litPoint(const dvec2& ndc, const Plane& plane) const {
  const dvec3 dir = rayDirection(ndc);
  const double denom = glm::dot(dir, plane.normal);
  if (denom == 0.0)
    return std::nullopt;
  const double t = glm::dot(plane.point - p_.position, plane.normal) / denom;
  if (!(t > 0.0))
    return std::nullopt;
  return p_.position + t * dir;
}

std::optional<dvec2> ProjectorModel::ndcThrough(const dvec3& p) const {
  const dvec3 v = p - p_.position;
  const double depth = glm::dot(v, axis_);
  if (!(depth > 0.0))
    return std::nullopt;
  const double sx = glm::dot(v, right_) / depth;
  const double sy = glm::dot(v, up_) / depth;
  return dvec2(2.0 * (sx * p_.throwRatio - p_.lensShift.x),
               2.0 * (sy * p_.throwRatio / aspect_ - p_.lensShift.y));
}

std::optional<dvec2> ProjectorModel::ndcLighting(const dvec3& p) const {
  const std::optional<dvec2> ndc = ndcThrough(p);
  if (!ndc || std::abs(ndc->x) > 1.0 || std::abs(ndc->y) > 1.0)
    return std::nullopt;
  return ndc;
}

FieldOfView ProjectorModel::fieldOfView() const {
  FieldOfView f;
  f.left = degrees(std::atan((-0.5 + p_.lensShift.x) / p_.throwRatio));
  f.right = degrees(std::atan((0.5 + p_.lensShift.x) / p_.throwRatio));
  f.bottom = degrees(std::atan((-0.5 + p_.lensShift.y) * aspect_ / p_.throwRatio));
  f.top = degrees(std::atan((0.5 + p_.lensShift.y) * aspect_ / p_.throwRatio));
  f.horizontal = f.right - f.left;
  f.vertical = f.top - f.bottom;
  return f;
}

} // namespace projection
