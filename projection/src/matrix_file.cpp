#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <projection/errors.h>
#include <projection/input.h>
#include <projection/matrix_file.h>

namespace projection {
namespace {

using Json = nlohmann::json;

// nlohmann's DOM parser, but a syntax error or a number out of a double's range is kept
// with its byte position instead of thrown away with it.
class Sax {
public:
  explicit Sax(Json& j) : dom_(j, false) {}
  bool null() { return dom_.null(); }
  bool boolean(bool v) { return dom_.boolean(v); }
  bool number_integer(Json::number_integer_t v) { return dom_.number_integer(v); }
  bool number_unsigned(Json::number_unsigned_t v) { return dom_.number_unsigned(v); }
  bool number_float(Json::number_float_t v, const Json::string_t& s) {
    return dom_.number_float(v, s);
  }
  bool string(Json::string_t& s) { return dom_.string(s); }
  bool binary(Json::binary_t& b) { return dom_.binary(b); }
  bool start_object(std::size_t n) { return dom_.start_object(n); }
  bool key(Json::string_t& k) { return dom_.key(k); }
  bool end_object() { return dom_.end_object(); }
  bool start_array(std::size_t n) { return dom_.start_array(n); }
  bool end_array() { return dom_.end_array(); }
  bool parse_error(std::size_t position, const std::string& token,
                   const nlohmann::detail::exception& e) {
    failed = true;
    byte = position;
    lastToken = token;
    overflow = e.id == 406; // out_of_range.406: a number too large for a double
    return false;
  }
  bool failed = false, overflow = false;
  size_t byte = 0;
  std::string lastToken;

private:
  nlohmann::detail::json_sax_dom_parser<Json> dom_;
};

} // namespace

dmat4 parseMatrixJson(std::string_view text, const std::string& name) {
  auto fail = [&](const std::string& field, const std::string& why) {
    return InputError(name, 0, field, why);
  };
  Json j;
  Sax sax(j);
  try {
    Json::sax_parse(text, &sax);
  } catch (const nlohmann::json::exception& e) {
    throw fail("",
               fmt::format("not valid JSON ({})", e.what())); // not expected: the Sax keeps errors
  }
  if (sax.failed) {
    // Where the token that stopped the parser begins (nlohmann reports where it ends):
    // byte and line, 1-based.
    const size_t at = std::min(sax.byte - std::min(sax.byte, sax.lastToken.size()), text.size());
    const int line = 1 + static_cast<int>(std::count(
                             text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    throw InputError(name, line, "",
                     sax.overflow ? fmt::format("the number {} is too large for a double (byte {})",
                                                quote(sax.lastToken), at + 1)
                                  : fmt::format("not valid JSON (byte {}, near {})", at + 1,
                                                quote(sax.lastToken)));
  }
  if (!j.is_object() || !j.contains("matrix"))
    throw fail("matrix", "missing: expected {\"matrix\": [[4 numbers], [..], [..], [..]]}, rows");
  for (const auto& [key, value] : j.items())
    if (key != "matrix")
      throw fail(printable(key), "unknown key (only \"matrix\" is read)");
  const Json& m = j["matrix"];
  if (!m.is_array() || m.size() != 4)
    throw fail("matrix", "must be 4 rows of 4 numbers");
  dvec4 rows[4];
  for (int r = 0; r < 4; ++r) {
    const Json& row = m[static_cast<size_t>(r)];
    if (!row.is_array() || row.size() != 4)
      throw fail(fmt::format("matrix[{}]", r), "must be a row of 4 numbers");
    for (int c = 0; c < 4; ++c) {
      const Json& x = row[static_cast<size_t>(c)];
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        throw fail(fmt::format("matrix[{}][{}]", r, c), "must be a finite number");
      if (std::abs(x.get<double>()) > kMaxMatrixEntry)
        throw fail(fmt::format("matrix[{}][{}]", r, c),
                   fmt::format("must be at most {:g} in absolute value (got {:g})", kMaxMatrixEntry,
                               x.get<double>()));
      rows[r][c] = x.get<double>();
    }
  }
  return mat4FromRows(rows[0], rows[1], rows[2], rows[3]);
}

dmat4 loadMatrixFile(const std::string& path) {
  return parseMatrixJson(readInputFile(path, "matrix file", kMaxTextFileBytes), path);
}

} // namespace projection
