// The window-on-world viewing metaphor of section 3.1 (Seipel & Lindkvist 2002).
//
// Conventions (docs/conventions.md):
//  - World frame: right-handed, metres, z up; the paper's physical frame (O, x, y, z).
//  - Column vectors, clip = clipFromWorld * world; names read right to left.
//  - Clip volume -w <= x, y, z <= w (OpenGL); NDC z in [-1, 1].
//  - Window NDC: a point on the window plane at C + s*(width/2)*h + t*(height/2)*u has
//    window NDC (s, t); the window itself is [-1, 1]^2. Because the frustum's near
//    rectangle is the window, a point on the window plane has NDC x, y equal to its
//    window NDC (the orthoscopic property), and any point maps to where the ray from
//    the eye through it crosses the window plane.
// Everything is computed in double.
#pragma once

#include <optional>

#include <projection/matrix.h>

namespace projection {

// The projection window (the image on the table). normal and up need not be unit
// length; up must be perpendicular to normal.
struct Window {
  dvec3 centre{0.0};
  dvec3 normal{0.0, 0.0, 1.0};
  dvec3 up{0.0, 1.0, 0.0};
  double width = 0.0;
  double height = 0.0;
};

struct ViewingInput {
  Window window;
  dvec3 eye{0.0};                     // VP, the centre of projection
  double farDistance = 0.0;           // glFrustum far = d + farDistance, as in the paper
  std::optional<double> nearDistance; // explicit near; unset: near = d (the window plane)
};

// Largest |cos| allowed between window.up and window.normal.
inline constexpr double kMaxUpNormalCosine = 1e-6;
// Smallest eye-to-window distance d accepted, in metres (d -> 0 is degenerate).
inline constexpr double kMinEyeDistance = 1e-6;
// Bounds on what is derived from the fields, each checked so that every matrix is finite
// and well conditioned and every pattern drawn on the window has a bounded size
// (docs/conventions.md, "Bounds"):
inline constexpr double kMinWindowSide = 1e-3;  // metres: width and height at least 1 mm,
inline constexpr double kMaxWindowAspect = 100; // within a factor of 100 of each other,
inline constexpr double kMinWindowAngle = 1e-4; // each at least 1e-4 d (0.1 mrad from the eye);
inline constexpr double kMinDepthRange = 1e-6;  // (far - near) / far at least 1e-6,
inline constexpr double kMaxFarOverNear = 1e6;  // far / near at most 1e6.

// Every intermediate quantity of section 3.1, named as in the paper.
struct Viewing {
  dvec3 C{0.0}; // window centre
  dvec3 n{0.0}; // unit window normal
  dvec3 u{0.0}; // unit up (vertical edge of the window)
  dvec3 h{0.0}; // h = u x n, unit, along the horizontal edge
  double width = 0.0, height = 0.0;
  dvec3 VP{0.0};                   // eye
  double d = 0.0;                  // d = (VP - C) . n, > 0
  dvec3 P{0.0};                    // P = VP - d n, the foot of the eye on the window plane
  dvec3 C1{0.0}, C2{0.0}, C3{0.0}; // lower-left, lower-right, upper-left corners
  // Frustum borders at the window plane (distance d), from the paper's equations.
  double left = 0.0, right = 0.0, bottom = 0.0, top = 0.0;
  // glFrustum arguments actually used: near and far distances, and the borders at
  // the near distance (equal to left..top when near = d).
  double near = 0.0, far = 0.0;
  bool explicitNear = false;
  double nearLeft = 0.0, nearRight = 0.0, nearBottom = 0.0, nearTop = 0.0;

  dmat4 viewFromWorld{1.0}; // T: the eye frame {VP, h, u, n} onto {O, x, y, z}
  dmat4 clipFromView{1.0};  // glFrustum(nearLeft, nearRight, nearBottom, nearTop, near, far)

  // The point of the window plane with window NDC q.
  dvec3 windowPoint(const dvec2& q) const {
    return C + (q.x * 0.5 * width) * h + (q.y * 0.5 * height) * u;
  }
  // Window NDC of a point (its orthogonal projection onto the window plane).
  dvec2 windowNdc(const dvec3& p) const {
    return dvec2(2.0 * glm::dot(p - C, h) / width, 2.0 * glm::dot(p - C, u) / height);
  }
};

// Computes section 3.1 for the given set-up. Throws SetupError naming the field
// ("window.width", "window.up", "viewer.eye", "frustum.far", "frustum.near", ...)
// when the set-up is degenerate: non-finite values, width or height <= 0, zero
// normal or up, up not perpendicular to normal, d <= 0 (eye on or behind the
// window plane), far <= 0, near <= 0 or near >= d + far.
Viewing computeViewing(const ViewingInput& in);

// The matrix of OpenGL's glFrustum(l, r, b, t, n, f).
dmat4 frustumMatrix(double l, double r, double b, double t, double n, double f);

} // namespace projection
