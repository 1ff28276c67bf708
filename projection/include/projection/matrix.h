// Small helpers for the double-precision GLM types used throughout projection/.
//
// Conventions: column vectors, p' = M * p. GLM stores matrices column-major
// like OpenGL, so m[c][r] is row r, column c. These helpers let code and tests
// speak in rows, as the mathematics is written.
#pragma once

#include <array>

#include <glm/glm.hpp>

namespace projection {

using glm::dmat3;
using glm::dmat4;
using glm::dvec2;
using glm::dvec3;
using glm::dvec4;

// The matrix whose rows are r0..r3.
inline dmat4 mat4FromRows(const dvec4& r0, const dvec4& r1, const dvec4& r2, const dvec4& r3) {
  return glm::transpose(dmat4(r0, r1, r2, r3));
}
inline dmat3 mat3FromRows(const dvec3& r0, const dvec3& r1, const dvec3& r2) {
  return glm::transpose(dmat3(r0, r1, r2));
}
// Row r of m (0-based).
inline dvec4 row(const dmat4& m, int r) {
  return dvec4(m[0][r], m[1][r], m[2][r], m[3][r]);
}
inline dvec3 row(const dmat3& m, int r) {
  return dvec3(m[0][r], m[1][r], m[2][r]);
}
inline void setRow(dmat4& m, int r, const dvec4& v) {
  for (int c = 0; c < 4; ++c)
    m[c][r] = v[c];
}

// The 16 numbers OpenGL's glLoadMatrixd expects: column after column.
inline std::array<double, 16> glColumnMajor(const dmat4& m) {
  std::array<double, 16> a{};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      a[static_cast<size_t>(4 * c + r)] = m[c][r];
  return a;
}

// Applies m to the point p (w = 1) and divides by w.
inline dvec3 transformPoint(const dmat4& m, const dvec3& p) {
  dvec4 q = m * dvec4(p, 1.0);
  return dvec3(q) / q.w;
}

} // namespace projection
