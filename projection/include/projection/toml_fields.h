// Reading TOML files field by field (site files here, scene files in scene/): every
// value checked for its type and range, every error an InputError naming the file, the
// line and the field ("window.width"), every key not asked for an error.
#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include <projection/matrix.h>

namespace projection {

// Field name -> line, for errors found after parsing.
using FieldLines = std::map<std::string, int, std::less<>>;

int lineOfNode(const toml::node& n);

// A value given on the command line (projection::SiteOverride) is parsed as a document of
// its own whose source is "--set TABLE.KEY": its errors name that, not the file, and its
// recorded line is kCommandLine.
inline constexpr int kCommandLine = -1;
bool fromCommandLine(const toml::node& n);
// file:line: field: why, or "<command line>: --set TABLE.KEY: why" for such a value.
[[noreturn]] void failAt(const std::string& file, const toml::node& n, const std::string& field,
                         const std::string& why);

// Reads a whole text file (readInputFile, at most kMaxTextFileBytes); InputError naming it
// when it cannot.
std::string readTextFile(const std::string& path, std::string_view what);
// Parses TOML; InputError with the line for malformed TOML.
toml::table parseToml(std::string_view text, const std::string& file);

// One table of a TOML file. `name` prefixes field names ("window" -> "window.width");
// empty for the top level.
class TomlFields {
public:
  TomlFields(std::string file, FieldLines& lines, const toml::table& table, std::string name);

  // Every key of the table must be one of `known`.
  void allowOnly(std::initializer_list<std::string_view> known) const;
  // The node of a key; InputError if it is required and missing. Records its line.
  const toml::node* find(std::string_view key, bool required) const;
  // A sub-table, or nullptr when absent and not required.
  const toml::table* table(std::string_view key, bool required) const;

  // Numbers: integers or floats, finite, |v| <= maxMagnitude.
  double number(std::string_view key) const;
  std::optional<double> optionalNumber(std::string_view key) const;
  double numberIn(std::string_view key, double lo, double hi, double fallback) const;
  dvec3 vec3(std::string_view key) const;
  std::optional<dvec3> optionalVec3(std::string_view key) const;
  std::optional<dvec2> optionalVec2(std::string_view key) const;
  // Two integers in [lo, hi].
  glm::ivec2 intPair(std::string_view key, int64_t lo, int64_t hi) const;
  std::optional<int64_t> optionalInteger(std::string_view key, int64_t lo, int64_t hi) const;
  std::optional<std::string> optionalString(std::string_view key) const;

  [[noreturn]] void fail(const toml::node& n, const std::string& field,
                         const std::string& why) const;
  std::string field(std::string_view key) const;
  const toml::table& raw() const { return table_; }
  const std::string& file() const { return file_; }

  double maxMagnitude = 1e4;

private:
  double toNumber(const toml::node& n, const std::string& f) const;
  const toml::array& array(const toml::node& n, const std::string& f, size_t count) const;

  std::string file_;
  FieldLines& lines_;
  const toml::table& table_;
  std::string name_;
};

} // namespace projection
