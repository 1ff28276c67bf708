// Matrix files: a user's own 4x4 (a keystone matrix to check), as JSON
//   {"matrix": [[m00, m01, m02, m03], [m10, ...], [...], [...]]}
// in rows, as mathematics is written (column vectors). Every entry finite and at most
// kMaxMatrixEntry in absolute value; no other key.
#pragma once

#include <string>
#include <string_view>

#include <projection/matrix.h>

namespace projection {

inline constexpr double kMaxMatrixEntry = 1e6;

// Parses the JSON text of a matrix file; `name` names it in errors. Throws InputError
// with the line of a syntax error or of a number too large for a double, or naming the
// entry ("matrix[1][2]") at fault.
dmat4 parseMatrixJson(std::string_view text, const std::string& name);
// Reads (readInputFile, at most kMaxTextFileBytes) and parses a matrix file.
dmat4 loadMatrixFile(const std::string& path);

} // namespace projection
