// Strict readers for the text formats OFF and OBJ: every problem is an InputError with
// the file and the line; nothing is returned unless the whole file is good.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

#include <projection/errors.h>
#include <scene/mesh.h>

namespace scene {
namespace {

using projection::InputError;

// Splits text into lines (1-based numbers) and whitespace-separated tokens, skipping
// what follows a '#'.
class Lines {
public:
  Lines(std::string_view text, const std::string& name) : text_(text), name_(name) {}
  // The next line with a token, or false at the end.
  bool next(std::vector<std::string_view>& tokens) {
    while (pos_ < text_.size()) {
      const size_t end = std::min(text_.find('\n', pos_), text_.size());
      std::string_view line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++number_;
      if (const size_t hash = line.find('#'); hash != std::string_view::npos)
        line = line.substr(0, hash);
      tokens.clear();
      size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && isSpace(line[i]))
          ++i;
        const size_t start = i;
        while (i < line.size() && !isSpace(line[i]))
          ++i;
        if (i > start)
          tokens.push_back(line.substr(start, i - start));
      }
      if (!tokens.empty())
        return true;
    }
    return false;
  }
  int number() const { return number_; }
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(name_, number_, "", why);
  }
  [[noreturn]] void failAtEnd(const std::string& why) const { throw InputError(name_, 0, "", why); }

private:
  static bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
  }
  std::string_view text_;
  const std::string& name_;
  size_t pos_ = 0;
  int number_ = 0;
};

float coordinate(const Lines& lines, std::string_view token) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (ec != std::errc() || end != token.data() + token.size())
    lines.fail("\"" + std::string(token) + "\" is not a number");
  if (!std::isfinite(v) || std::abs(v) > kMaxCoordinate)
    lines.fail("coordinate " + std::string(token) + " is not finite or larger than 1e6");
  return static_cast<float>(v);
}

int64_t integer(const Lines& lines, std::string_view token, const char* what) {
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (ec != std::errc() || end != token.data() + token.size())
    lines.fail(std::string(what) + " \"" + std::string(token) + "\" is not an integer");
  return v;
}

// Appends the face as a fan of triangles.
void addFace(Mesh& m, const std::vector<uint32_t>& face) {
  for (size_t k = 1; k + 1 < face.size(); ++k)
    m.indices.insert(m.indices.end(), {face[0], face[k], face[k + 1]});
}

} // namespace

Mesh parseOff(std::string_view text, const std::string& name) {
  Lines lines(text, name);
  std::vector<std::string_view> t;
  if (!lines.next(t))
    lines.failAtEnd("empty file: no OFF header");
  size_t first = 0;
  if (t[0] == "OFF") {
    first = 1;
  } else if (t[0].size() >= 3 && t[0].substr(t[0].size() - 3) == "OFF") {
    lines.fail("the OFF variant \"" + std::string(t[0]) + "\" is not supported (plain OFF only)");
  } else if (t[0].rfind("OFF", 0) == 0) {
    lines.fail("malformed OFF header \"" + std::string(t[0]) + "\"");
  } else {
    lines.fail("not an OFF file (the first word is \"" + std::string(t[0]) + "\", not OFF)");
  }
  if (t.size() == first) { // the counts on the next line
    if (!lines.next(t))
      lines.failAtEnd("truncated: no vertex and face counts after OFF");
    first = 0;
  }
  if (t.size() - first != 3)
    lines.fail("expected the counts \"vertices faces edges\"");
  const int64_t nv = integer(lines, t[first], "vertex count");
  const int64_t nf = integer(lines, t[first + 1], "face count");
  integer(lines, t[first + 2], "edge count");
  if (nv < 0 || nf < 0 || nv > (int64_t(1) << 28) || nf > (int64_t(1) << 28))
    lines.fail("vertex or face count out of range");
  Mesh m;
  // Reserve no more than the file can hold (a vertex line takes at least 6 bytes), so
  // that a tiny file declaring 2^28 vertices is refused as truncated, not by running out
  // of memory first.
  m.positions.reserve(std::min(static_cast<size_t>(nv), text.size() / 6));
  for (int64_t i = 0; i < nv; ++i) {
    if (!lines.next(t))
      lines.failAtEnd("truncated: " + std::to_string(nv) + " vertices declared, " +
                      std::to_string(i) + " found");
    if (t.size() != 3)
      lines.fail("a vertex needs 3 coordinates (found " + std::to_string(t.size()) + ")");
    m.positions.emplace_back(coordinate(lines, t[0]), coordinate(lines, t[1]),
                             coordinate(lines, t[2]));
  }
  std::vector<uint32_t> face;
  for (int64_t i = 0; i < nf; ++i) {
    if (!lines.next(t))
      lines.failAtEnd("truncated: " + std::to_string(nf) + " faces declared, " + std::to_string(i) +
                      " found");
    const int64_t k = integer(lines, t[0], "face size");
    if (k < 3)
      lines.fail("a face needs at least 3 vertices (found " + std::to_string(k) + ")");
    if (static_cast<int64_t>(t.size()) < k + 1)
      lines.fail("the face lists fewer than its " + std::to_string(k) + " vertices");
    face.clear();
    for (int64_t j = 1; j <= k; ++j) {
      const int64_t v = integer(lines, t[static_cast<size_t>(j)], "vertex index");
      if (v < 0 || v >= nv)
        lines.fail("vertex index " + std::to_string(v) + " is out of range [0, " +
                   std::to_string(nv) + ")");
      face.push_back(static_cast<uint32_t>(v));
    }
    addFace(m, face); // anything after the indices (a face colour) is ignored
  }
  if (lines.next(t))
    lines.fail("unexpected data after the " + std::to_string(nf) + " declared faces");
  if (m.indices.empty())
    lines.failAtEnd("mesh has no faces");
  return m;
}

Mesh parseObj(std::string_view text, const std::string& name) {
  Lines lines(text, name);
  std::vector<std::string_view> t;
  Mesh m;
  struct PendingFace {
    int line;
    std::vector<int64_t> v;
  };
  std::vector<PendingFace> faces;
  while (lines.next(t)) {
    if (t[0] == "v") {
      if (t.size() != 4 && t.size() != 5)
        lines.fail("a vertex needs 3 coordinates (and an optional w)");
      m.positions.emplace_back(coordinate(lines, t[1]), coordinate(lines, t[2]),
                               coordinate(lines, t[3]));
    } else if (t[0] == "f") {
      if (t.size() < 4)
        lines.fail("a face needs at least 3 vertices (found " + std::to_string(t.size() - 1) + ")");
      PendingFace f{lines.number(), {}};
      for (size_t j = 1; j < t.size(); ++j) {
        const std::string_view ref = t[j].substr(0, t[j].find('/')); // v, v/t, v/t/n, v//n
        const int64_t v = integer(lines, ref, "vertex index");
        if (v == 0)
          lines.fail("vertex index 0 (OBJ indices start at 1)");
        if (v < 0)
          lines.fail("negative (relative) vertex index " + std::to_string(v) + " is not supported");
        f.v.push_back(v);
      }
      faces.push_back(std::move(f));
    } else if (t[0] == "vn" || t[0] == "vt" || t[0] == "vp" || t[0] == "g" || t[0] == "o" ||
               t[0] == "s" || t[0] == "usemtl" || t[0] == "mtllib" || t[0] == "l" || t[0] == "p") {
      continue; // not geometry the testbed uses
    } else {
      lines.fail("unknown OBJ statement \"" + std::string(t[0]) + "\"");
    }
  }
  std::vector<uint32_t> face;
  const int64_t nv = static_cast<int64_t>(m.positions.size());
  for (const PendingFace& f : faces) {
    face.clear();
    for (int64_t v : f.v) {
      if (v > nv)
        throw InputError(name, f.line, "",
                         "vertex index " + std::to_string(v) + " is out of range [1, " +
                             std::to_string(nv) + "]");
      face.push_back(static_cast<uint32_t>(v - 1));
    }
    addFace(m, face);
  }
  if (m.indices.empty())
    lines.failAtEnd("mesh has no faces");
  return m;
}

} // namespace scene
