// The strict STL reader, binary and ASCII. STL stores every triangle's corners on their
// own; corners at exactly the same position are joined into one vertex, so that the mesh
// has shared vertices (and smooth vertex normals) as the other formats do.
//
// A file is binary when its size is exactly 84 + 50 n bytes for the n its header declares
// (a binary header may itself begin with "solid"), else ASCII when it begins with "solid".
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>

#include <fmt/format.h>

#include <projection/errors.h>
#include <projection/input.h>
#include <scene/mesh.h>

namespace scene {
namespace {

using projection::InputError;
using projection::quote;

// Joins corners at bit-identical positions (+0 and -0 apart, as the bits differ).
class Welder {
public:
  explicit Welder(Mesh& m) : m_(m) {}
  uint32_t vertex(const glm::vec3& p) {
    Key k;
    std::memcpy(k.bits, &p, sizeof k.bits);
    const auto [it, added] = index_.try_emplace(k, static_cast<uint32_t>(m_.positions.size()));
    if (added)
      m_.positions.push_back(p);
    return it->second;
  }

private:
  struct Key {
    uint32_t bits[3];
    bool operator==(const Key& o) const {
      return bits[0] == o.bits[0] && bits[1] == o.bits[1] && bits[2] == o.bits[2];
    }
  };
  struct Hash {
    size_t operator()(const Key& k) const {
      uint64_t h = 1469598103934665603ull;
      for (uint32_t b : k.bits)
        h = (h ^ b) * 1099511628211ull;
      return static_cast<size_t>(h);
    }
  };
  Mesh& m_;
  std::unordered_map<Key, uint32_t, Hash> index_;
};

// STL's numbers are little-endian, whatever the machine.
uint32_t littleEndian(const char* p) {
  uint32_t v = 0;
  for (int k = 3; k >= 0; --k)
    v = (v << 8) | static_cast<unsigned char>(p[k]);
  return v;
}

bool usable(float v) {
  return std::isfinite(v) && std::abs(v) <= kMaxCoordinate;
}

Mesh parseBinary(std::string_view bytes, uint32_t count, const std::string& name) {
  Mesh m;
  Welder weld(m);
  m.indices.reserve(3 * static_cast<size_t>(count));
  for (uint32_t t = 0; t < count; ++t) {
    const char* rec = bytes.data() + 84 + 50 * static_cast<size_t>(t);
    for (int c = 0; c < 3; ++c) {
      float p[3];
      for (int k = 0; k < 3; ++k) // after the facet normal
        p[k] = std::bit_cast<float>(littleEndian(rec + 12 + 12 * c + 4 * k));
      for (int k = 0; k < 3; ++k)
        if (!usable(p[k]))
          throw InputError(name, 0, "",
                           fmt::format("triangle {}, corner {}: coordinate {} is not finite or "
                                       "larger than 1e6",
                                       t, c + 1, "xyz"[k]));
      m.indices.push_back(weld.vertex(glm::vec3(p[0], p[1], p[2])));
    }
  }
  return m;
}

// The ASCII grammar, word by word.
class Words {
public:
  Words(std::string_view text, const std::string& name) : text_(text), name_(name) {}
  std::string_view next(const char* expected) {
    while (pos_ < text_.size() && isSpace(text_[pos_]))
      if (text_[pos_++] == '\n')
        ++line_;
    if (pos_ == text_.size())
      throw InputError(
          name_, 0, "",
          fmt::format("truncated ASCII STL: the file ends where {} belongs", expected));
    const size_t start = pos_;
    while (pos_ < text_.size() && !isSpace(text_[pos_]))
      ++pos_;
    return text_.substr(start, pos_ - start);
  }
  void expect(std::string_view word) {
    const std::string_view w = next(std::string(word).c_str());
    if (w != word)
      fail(fmt::format("expected \"{}\", found {}", word, quote(w)));
  }
  float number(const char* what) {
    const std::string_view w = next(what);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || end != w.data() + w.size())
      fail(fmt::format("{}: {} is not a number", what, quote(w)));
    if (!std::isfinite(v) || std::abs(v) > kMaxCoordinate)
      fail(fmt::format("{}: {} is not finite or larger than 1e6", what, quote(w)));
    return static_cast<float>(v);
  }
  // The rest of the current line (a solid's name).
  void skipLine() {
    while (pos_ < text_.size() && text_[pos_] != '\n')
      ++pos_;
  }
  bool atEnd() {
    while (pos_ < text_.size() && isSpace(text_[pos_]))
      if (text_[pos_++] == '\n')
        ++line_;
    return pos_ == text_.size();
  }
  [[noreturn]] void fail(const std::string& why) const { throw InputError(name_, line_, "", why); }

private:
  static bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
  }
  std::string_view text_;
  const std::string& name_;
  size_t pos_ = 0;
  int line_ = 1;
};

Mesh parseAscii(std::string_view text, const std::string& name) {
  Mesh m;
  Welder weld(m);
  Words w(text, name);
  w.expect("solid");
  w.skipLine();
  for (;;) {
    const std::string_view word = w.next("facet or endsolid");
    if (word == "endsolid")
      break;
    if (word != "facet")
      w.fail(fmt::format("expected \"facet\" or \"endsolid\", found {}", quote(word)));
    w.expect("normal");
    for (int k = 0; k < 3; ++k)
      w.number("facet normal");
    w.expect("outer");
    w.expect("loop");
    for (int c = 0; c < 3; ++c) {
      w.expect("vertex");
      const float x = w.number("vertex"), y = w.number("vertex"), z = w.number("vertex");
      m.indices.push_back(weld.vertex(glm::vec3(x, y, z)));
    }
    w.expect("endloop");
    w.expect("endfacet");
  }
  w.skipLine(); // the solid's name again
  if (!w.atEnd())
    w.fail("unexpected data after endsolid");
  return m;
}

} // namespace

Mesh parseStl(std::string_view bytes, const std::string& name) {
  Mesh m;
  if (bytes.size() >= 84 &&
      bytes.size() == 84 + 50 * static_cast<uint64_t>(littleEndian(bytes.data() + 80))) {
    m = parseBinary(bytes, littleEndian(bytes.data() + 80), name);
  } else {
    if (bytes.substr(0, 5) != "solid")
      throw InputError(name, 0, "",
                       "truncated or malformed binary STL (its size is not 84 + 50 bytes per "
                       "triangle it declares), and not ASCII STL (no \"solid\" at the start)");
    m = parseAscii(bytes, name);
  }
  if (m.indices.empty())
    throw InputError(name, 0, "", "mesh has no faces");
  return m;
}

} // namespace scene
