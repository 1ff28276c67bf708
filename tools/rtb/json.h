// How rtb writes numbers, vectors and matrices into its JSON reports (frame.json,
// crosscheck.json, keystone.json, explain --json): matrices as rows (mathematics'
// order, column vectors), and a number that is not finite as null (JSON has no infinity:
// an unbounded distance).
#pragma once

#include <cmath>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

namespace rtb {

inline nlohmann::ordered_json jsonNumber(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}
inline nlohmann::ordered_json jsonVec(const glm::dvec2& v) {
  return nlohmann::ordered_json::array({v.x, v.y});
}
inline nlohmann::ordered_json jsonVec(const glm::dvec3& v) {
  return nlohmann::ordered_json::array({v.x, v.y, v.z});
}
inline nlohmann::ordered_json jsonRows(const glm::dmat3& m) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (int r = 0; r < 3; ++r)
    j.push_back(nlohmann::ordered_json::array({m[0][r], m[1][r], m[2][r]}));
  return j;
}
inline nlohmann::ordered_json jsonRows(const glm::dmat4& m) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (int r = 0; r < 4; ++r)
    j.push_back(nlohmann::ordered_json::array({m[0][r], m[1][r], m[2][r], m[3][r]}));
  return j;
}

} // namespace rtb
