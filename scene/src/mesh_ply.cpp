// The strict PLY reader (ascii, binary_little_endian and binary_big_endian 1.0).
//
// The header is read in full and checked before any of the body is: its size is bounded,
// every element and property is known, and the bytes the declared counts need at the least
// must be in the file, so that no count can make the reader reserve or loop beyond what
// the file holds. Then the body is read element by element with every value checked; the
// vertex element's x, y, z and the face element's vertex_indices (or vertex_index) list
// are kept, other properties and elements are read past.
#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <projection/errors.h>
#include <projection/input.h>
#include <scene/mesh.h>

namespace scene {
namespace {

using projection::InputError;
using projection::quote;

constexpr size_t kMaxHeaderBytes = 64 * 1024;
constexpr size_t kMaxElements = 64;
constexpr size_t kMaxProperties = 256;   // per element
constexpr uint64_t kMaxCount = 1u << 28; // vertices or faces, as the OFF reader

enum class Format { Ascii, LittleEndian, BigEndian };

enum class Type { I8, U8, I16, U16, I32, U32, F32, F64 };

std::optional<Type> parseType(std::string_view s) {
  static constexpr std::pair<std::string_view, Type> kNames[] = {
      {"char", Type::I8},   {"int8", Type::I8},     {"uchar", Type::U8},   {"uint8", Type::U8},
      {"short", Type::I16}, {"int16", Type::I16},   {"ushort", Type::U16}, {"uint16", Type::U16},
      {"int", Type::I32},   {"int32", Type::I32},   {"uint", Type::U32},   {"uint32", Type::U32},
      {"float", Type::F32}, {"float32", Type::F32}, {"double", Type::F64}, {"float64", Type::F64}};
  for (const auto& [name, t] : kNames)
    if (name == s)
      return t;
  return std::nullopt;
}

size_t sizeOf(Type t) {
  switch (t) {
  case Type::I8:
  case Type::U8:
    return 1;
  case Type::I16:
  case Type::U16:
    return 2;
  case Type::I32:
  case Type::U32:
  case Type::F32:
    return 4;
  case Type::F64:
    return 8;
  }
  return 0;
}

bool isInteger(Type t) {
  return t != Type::F32 && t != Type::F64;
}

struct Property {
  std::string name;
  Type type = Type::F32;
  std::optional<Type> listCount; // a list: the type of its length
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
  int line = 0;
};

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  size_t bodyStart = 0;
  int bodyLine = 0; // the line of the body's first byte (ascii)
};

// The header's lines, one at a time.
class HeaderLines {
public:
  HeaderLines(std::string_view bytes, const std::string& name) : bytes_(bytes), name_(name) {}
  // The words of the next line; false at the end of the header's space.
  bool next(std::vector<std::string_view>& words) {
    const size_t end = bytes_.find('\n', pos_);
    if (end == std::string_view::npos || end >= kMaxHeaderBytes)
      return false;
    std::string_view line = bytes_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++number_;
    if (!line.empty() && line.back() == '\r')
      line.remove_suffix(1);
    words.clear();
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
        ++i;
      const size_t start = i;
      while (i < line.size() && line[i] != ' ' && line[i] != '\t')
        ++i;
      if (i > start)
        words.push_back(line.substr(start, i - start));
    }
    return true;
  }
  size_t position() const { return pos_; }
  int number() const { return number_; }
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(name_, number_, "", why);
  }

private:
  std::string_view bytes_;
  const std::string& name_;
  size_t pos_ = 0;
  int number_ = 0;
};

Header parseHeader(std::string_view bytes, const std::string& name) {
  HeaderLines lines(bytes, name);
  std::vector<std::string_view> w;
  if (!lines.next(w) || w.size() != 1 || w[0] != "ply")
    throw InputError(name, bytes.substr(0, 3) == "ply" ? 1 : 0, "",
                     "not a PLY file (it must begin with the line \"ply\")");
  Header h;
  bool haveFormat = false, ended = false;
  while (!ended && lines.next(w)) {
    if (w.empty())
      lines.fail("empty line in the PLY header");
    if (w[0] == "comment" || w[0] == "obj_info")
      continue;
    if (w[0] == "format") {
      if (haveFormat)
        lines.fail("a second format line");
      if (!h.elements.empty())
        lines.fail("the format line must come before the elements");
      if (w.size() != 3 || w[2] != "1.0")
        lines.fail("expected \"format ascii|binary_little_endian|binary_big_endian 1.0\"");
      if (w[1] == "ascii")
        h.format = Format::Ascii;
      else if (w[1] == "binary_little_endian")
        h.format = Format::LittleEndian;
      else if (w[1] == "binary_big_endian")
        h.format = Format::BigEndian;
      else
        lines.fail("unknown PLY format " + quote(w[1]));
      haveFormat = true;
    } else if (w[0] == "element") {
      if (!haveFormat)
        lines.fail("an element before the format line");
      if (w.size() != 3)
        lines.fail("expected \"element NAME COUNT\"");
      Element e;
      e.name = std::string(w[1]);
      e.line = lines.number();
      const auto [end, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (ec != std::errc() || end != w[2].data() + w[2].size())
        lines.fail("element count " + quote(w[2]) + " is not a non-negative integer");
      if (e.count > kMaxCount)
        lines.fail(
            fmt::format("element count {} is larger than the {} accepted", e.count, kMaxCount));
      for (const Element& other : h.elements)
        if (other.name == e.name)
          lines.fail("a second element " + quote(e.name));
      if (h.elements.size() == kMaxElements)
        lines.fail(fmt::format("more than {} elements", kMaxElements));
      h.elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (h.elements.empty())
        lines.fail("a property before any element");
      Element& e = h.elements.back();
      if (e.properties.size() == kMaxProperties)
        lines.fail(
            fmt::format("more than {} properties in element {}", kMaxProperties, quote(e.name)));
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        const auto count = parseType(w[2]);
        const auto item = parseType(w[3]);
        if (!count || !item)
          lines.fail("unknown property type " + quote(!count ? w[2] : w[3]));
        if (!isInteger(*count))
          lines.fail("a list's length type must be an integer type (got " + quote(w[2]) + ")");
        p.listCount = count;
        p.type = *item;
        p.name = std::string(w[4]);
      } else if (w.size() == 3) {
        const auto t = parseType(w[1]);
        if (!t)
          lines.fail("unknown property type " + quote(w[1]));
        p.type = *t;
        p.name = std::string(w[2]);
      } else {
        lines.fail("expected \"property TYPE NAME\" or \"property list TYPE TYPE NAME\"");
      }
      for (const Property& other : e.properties)
        if (other.name == p.name)
          lines.fail("a second property " + quote(p.name) + " in element " + quote(e.name));
      e.properties.push_back(std::move(p));
    } else if (w[0] == "end_header") {
      if (w.size() != 1)
        lines.fail("unexpected words after end_header");
      ended = true;
    } else {
      lines.fail("unknown PLY header line " + quote(w[0]));
    }
  }
  if (!ended)
    throw InputError(name, 0, "",
                     fmt::format("truncated PLY header: no end_header line in its first {} KiB",
                                 kMaxHeaderBytes / 1024));
  if (!haveFormat)
    lines.fail("no format line in the PLY header");
  h.bodyStart = lines.position();
  h.bodyLine = lines.number() + 1;
  return h;
}

// The fewest bytes an element's items take: binary, each scalar's size and each list's
// length; ascii, one digit and one separator per value.
uint64_t leastBytesPerItem(const Element& e, Format format) {
  uint64_t n = 0;
  for (const Property& p : e.properties)
    n += format == Format::Ascii ? 2 : sizeOf(p.listCount.value_or(p.type));
  return n;
}

// Reads values from the body.
class Body {
public:
  Body(std::string_view bytes, const Header& h, const std::string& name)
      : bytes_(bytes), pos_(h.bodyStart), format_(h.format), line_(h.bodyLine), name_(name) {}

  double value(Type t, const char* what) {
    return format_ == Format::Ascii ? asciiValue(t, what) : binaryValue(t, what);
  }

  // Nothing but whitespace (ascii) or nothing at all (binary) may follow the elements.
  void expectEnd() {
    if (format_ == Format::Ascii) {
      skipSpace();
      if (pos_ < bytes_.size())
        fail("unexpected data after the declared elements");
    } else if (pos_ < bytes_.size()) {
      throw InputError(name_, 0, "",
                       fmt::format("{} bytes of unexpected data after the declared elements",
                                   bytes_.size() - pos_));
    }
  }

  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(name_, format_ == Format::Ascii ? line_ : 0, "", why);
  }
  [[noreturn]] void truncated(const char* what) const {
    throw InputError(name_, 0, "", fmt::format("truncated: the file ends inside {}", what));
  }
  size_t remaining() const { return bytes_.size() - pos_; }
  bool binary() const { return format_ != Format::Ascii; }

private:
  void skipSpace() {
    while (pos_ < bytes_.size()) {
      const char c = bytes_[pos_];
      if (c == '\n')
        ++line_;
      else if (c != ' ' && c != '\t' && c != '\r')
        break;
      ++pos_;
    }
  }

  double asciiValue(Type t, const char* what) {
    skipSpace();
    if (pos_ == bytes_.size())
      truncated(what);
    size_t end = pos_;
    while (end < bytes_.size() && bytes_[end] != ' ' && bytes_[end] != '\t' &&
           bytes_[end] != '\r' && bytes_[end] != '\n')
      ++end;
    const std::string_view token = bytes_.substr(pos_, end - pos_);
    pos_ = end;
    double v = 0.0;
    if (isInteger(t)) {
      int64_t i = 0;
      const auto [p, ec] = std::from_chars(token.data(), token.data() + token.size(), i);
      if (ec != std::errc() || p != token.data() + token.size())
        fail(fmt::format("{}: {} is not an integer", what, quote(token)));
      v = static_cast<double>(i);
      if (!inRange(t, v))
        fail(fmt::format("{}: {} is out of range for its type", what, quote(token)));
    } else {
      const auto [p, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
      if (ec != std::errc() || p != token.data() + token.size())
        fail(fmt::format("{}: {} is not a number", what, quote(token)));
    }
    return v;
  }

  double binaryValue(Type t, const char* what) {
    const size_t n = sizeOf(t);
    if (remaining() < n)
      truncated(what);
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, n);
    pos_ += n;
    const bool swap =
        (format_ == Format::BigEndian) == (std::endian::native == std::endian::little);
    if (swap)
      std::reverse(b, b + n);
    auto as = [&]<typename T>(T) {
      T x;
      std::memcpy(&x, b, sizeof x);
      return static_cast<double>(x);
    };
    switch (t) {
    case Type::I8:
      return as(int8_t{});
    case Type::U8:
      return as(uint8_t{});
    case Type::I16:
      return as(int16_t{});
    case Type::U16:
      return as(uint16_t{});
    case Type::I32:
      return as(int32_t{});
    case Type::U32:
      return as(uint32_t{});
    case Type::F32:
      return as(float{});
    case Type::F64:
      return as(double{});
    }
    return 0.0;
  }

  static bool inRange(Type t, double v) {
    switch (t) {
    case Type::I8:
      return v >= -128 && v <= 127;
    case Type::U8:
      return v >= 0 && v <= 255;
    case Type::I16:
      return v >= -32768 && v <= 32767;
    case Type::U16:
      return v >= 0 && v <= 65535;
    case Type::I32:
      return v >= -2147483648.0 && v <= 2147483647.0;
    case Type::U32:
      return v >= 0 && v <= 4294967295.0;
    default:
      return true;
    }
  }

  std::string_view bytes_;
  size_t pos_;
  Format format_;
  int line_;
  const std::string& name_;
};

} // namespace

Mesh parsePly(std::string_view bytes, const std::string& name) {
  const Header h = parseHeader(bytes, name);
  auto headerFail = [&](int line, const std::string& why) {
    throw InputError(name, line, "", why);
  };

  // Which element and properties hold the geometry.
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  int coordinate[3] = {-1, -1, -1};
  int faceList = -1;
  uint64_t least = 0;
  for (const Element& e : h.elements) {
    const uint64_t per = leastBytesPerItem(e, h.format);
    least += per * e.count; // counts <= 2^28, per <= 256 * 8: no overflow
    if (e.name == "vertex") {
      vertex = &e;
      for (size_t i = 0; i < e.properties.size(); ++i)
        for (int k = 0; k < 3; ++k)
          if (e.properties[i].name == std::string_view(&"xyz"[k], 1)) {
            if (e.properties[i].listCount)
              headerFail(e.line, fmt::format("vertex property {} must not be a list", "xyz"[k]));
            coordinate[k] = static_cast<int>(i);
          }
      for (int k = 0; k < 3; ++k)
        if (coordinate[k] < 0)
          headerFail(e.line, fmt::format("the vertex element has no property {}", "xyz"[k]));
    } else if (e.name == "face") {
      face = &e;
      for (size_t i = 0; i < e.properties.size(); ++i)
        if (e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index") {
          if (faceList >= 0)
            headerFail(e.line, "the face element has both vertex_indices and vertex_index");
          if (!e.properties[i].listCount || !isInteger(e.properties[i].type))
            headerFail(e.line, "the face element's " + e.properties[i].name +
                                   " must be a list of integers");
          faceList = static_cast<int>(i);
        }
      if (faceList < 0)
        headerFail(e.line, "the face element has no vertex_indices list");
    }
  }
  if (vertex == nullptr)
    headerFail(0, "no vertex element");
  if (face == nullptr || face->count == 0)
    headerFail(0, "mesh has no faces (no face element, or a count of 0)");
  const uint64_t body = bytes.size() - h.bodyStart;
  if (least > body)
    headerFail(0, fmt::format("truncated: the header's element counts need at least {} bytes, the "
                              "file holds {} after its header",
                              least, body));

  Mesh m;
  m.positions.reserve(vertex->count);
  m.indices.reserve(3 * face->count);
  Body in(bytes, h, name);
  std::vector<uint32_t> polygon;
  for (const Element& e : h.elements) {
    for (uint64_t item = 0; item < e.count; ++item) {
      double xyz[3] = {0.0, 0.0, 0.0};
      for (size_t pi = 0; pi < e.properties.size(); ++pi) {
        const Property& p = e.properties[pi];
        if (!p.listCount) {
          const double v = in.value(p.type, e.name.c_str());
          if (&e == vertex)
            for (int k = 0; k < 3; ++k)
              if (coordinate[k] == static_cast<int>(pi)) {
                if (!std::isfinite(v) || std::abs(v) > kMaxCoordinate)
                  in.fail(fmt::format("vertex {}: coordinate {} is not finite or larger than 1e6",
                                      item, "xyz"[k]));
                xyz[k] = v;
              }
          continue;
        }
        const double length = in.value(*p.listCount, "a list length");
        if (length < 0)
          in.fail(fmt::format("{} {}: negative list length", e.name, item));
        const bool isFace = &e == face && static_cast<int>(pi) == faceList;
        if (isFace && length < 3)
          in.fail(fmt::format("face {} has {} vertices (at least 3 needed)", item, length));
        // A list cannot be longer than the rest of the file can hold.
        if (length * (in.binary() ? static_cast<double>(sizeOf(p.type)) : 2.0) >
            static_cast<double>(in.remaining()))
          in.truncated(isFace ? "a face" : "a list");
        polygon.clear();
        for (uint64_t k = 0; k < static_cast<uint64_t>(length); ++k) {
          const double v = in.value(p.type, isFace ? "a face" : "a list");
          if (!isFace)
            continue;
          if (v < 0 || v >= static_cast<double>(vertex->count))
            in.fail(fmt::format("face {}: vertex index {} is out of range [0, {})", item, v,
                                vertex->count));
          polygon.push_back(static_cast<uint32_t>(v));
        }
        for (size_t k = 1; k + 1 < polygon.size(); ++k)
          m.indices.insert(m.indices.end(), {polygon[0], polygon[k], polygon[k + 1]});
      }
      if (&e == vertex)
        m.positions.emplace_back(static_cast<float>(xyz[0]), static_cast<float>(xyz[1]),
                                 static_cast<float>(xyz[2]));
    }
  }
  in.expectEnd();
  return m;
}

} // namespace scene
