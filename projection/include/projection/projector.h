// A physical projector: pose, lens and resolution, and the map between its
// pixels and the points of a plane it lights.
//
// Lens model (a pinhole with lens shift, square pixels):
//  - axis a: unit vector from position towards lookAt (the optical axis);
//  - right r = normalize(a x upHint), up v = r x a;
//  - throwRatio = throw distance / image width, measured on the optical axis;
//  - lensShift = offset of the image centre from the optical axis, in image
//    widths (x) and heights (y); (0, 0.5) puts the bottom edge on the axis.
// Projector NDC (x, y) in [-1, 1]^2 leaves along
//     dir(x, y) = a + r * (x/2 + shift.x) / throwRatio + v * (y/2 + shift.y) * aspect / throwRatio
// with aspect = resolution.y / resolution.x; dir . a = 1.
// Projector pixels are in GL window coordinates: origin at the bottom-left corner of
// the image, x right, y up, pixel (i, j) covers [i, i+1] x [j, j+1], centre at +0.5.
#pragma once

#include <optional>

#include <glm/glm.hpp>

#include <projection/matrix.h>

namespace projection {

struct Projector {
  dvec3 position{0.0};
  dvec3 lookAt{0.0};
  dvec3 upHint{0.0, 0.0, 1.0};
  double throwRatio = 0.0;
  dvec2 lensShift{0.0};
  glm::ivec2 resolution{0};
};

// Largest projector resolution accepted along either axis (the rasteriser's limit).
inline constexpr int kMaxResolution = 8192;
// Throw ratios accepted (real lenses run from about 0.2 to 10).
inline constexpr double kMinThrowRatio = 0.05;
inline constexpr double kMaxThrowRatio = 100.0;

struct Plane {
  dvec3 point{0.0};
  dvec3 normal{0.0, 0.0, 1.0}; // unit
};

// Field of view: angles in degrees from the optical axis to each image edge
// (left and bottom negative when the edge is on that side of the axis), and the totals.
struct FieldOfView {
  double left = 0.0, right = 0.0, bottom = 0.0, top = 0.0;
  double horizontal = 0.0, vertical = 0.0;
};

class ProjectorModel {
public:
  // Throws SetupError ("projector.position", "projector.look_at", "projector.up_hint",
  // "projector.throw_ratio", "projector.lens_shift", "projector.resolution") for
  // non-finite values, lookAt == position, upHint zero or parallel to the axis,
  // throwRatio outside [kMinThrowRatio, kMaxThrowRatio], or a resolution outside
  // [1, kMaxResolution].
  explicit ProjectorModel(const Projector& p);

  const Projector& parameters() const { return p_; }
  const dvec3& axis() const { return axis_; }
  const dvec3& right() const { return right_; }
  const dvec3& up() const { return up_; }
  double aspect() const { return aspect_; }

  dvec2 pixelToNdc(const dvec2& pixel) const;
  dvec2 ndcToPixel(const dvec2& ndc) const;

  // The direction the light of projector NDC `ndc` travels (dir . axis = 1).
  dvec3 rayDirection(const dvec2& ndc) const;

  // The point of `plane` lit by projector NDC `ndc`; empty when that ray runs
  // parallel to the plane or meets it behind the projector.
  std::optional<dvec3> litPoint(const dvec2& ndc, const Plane& plane) const;

  // The projector NDC whose light passes through `p`; empty when p is not in
  // front of the projector. The result may lie outside [-1, 1]^2 (not lit).
  std::optional<dvec2> ndcThrough(const dvec3& p) const;
  // The same, but only when that NDC lies in the image ([-1, 1]^2): p is lit.
  std::optional<dvec2> ndcLighting(const dvec3& p) const;

  FieldOfView fieldOfView() const;

private:
  Projector p_;
  dvec3 axis_{0.0}, right_{0.0}, up_{0.0};
  double aspect_ = 1.0;
};

} // namespace projection
