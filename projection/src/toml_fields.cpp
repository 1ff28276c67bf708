#include <cmath>

#include <fmt/format.h>

#include <projection/errors.h>
#include <projection/input.h>
#include <projection/toml_fields.h>

namespace projection {
namespace {

std::string typeName(const toml::node& n) {
  switch (n.type()) {
  case toml::node_type::table:
    return "a table";
  case toml::node_type::array:
    return "an array";
  case toml::node_type::string:
    return "a string";
  case toml::node_type::integer:
    return "an integer";
  case toml::node_type::floating_point:
    return "a float";
  case toml::node_type::boolean:
    return "a boolean";
  default:
    return "a date or time";
  }
}

} // namespace

int lineOfNode(const toml::node& n) {
  return fromCommandLine(n) ? kCommandLine : static_cast<int>(n.source().begin.line);
}

bool fromCommandLine(const toml::node& n) {
  const auto& path = n.source().path;
  return path && path->rfind("--set ", 0) == 0;
}

void failAt(const std::string& file, const toml::node& n, const std::string& field,
            const std::string& why) {
  if (fromCommandLine(n))
    throw InputError("<command line>", 0, *n.source().path, why);
  throw InputError(file, lineOfNode(n), field, why);
}

std::string readTextFile(const std::string& path, std::string_view what) {
  return readInputFile(path, what, kMaxTextFileBytes);
}

toml::table parseToml(std::string_view text, const std::string& file) {
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, static_cast<int>(e.source().begin.line), "",
                     fmt::format("malformed TOML: {}", e.description()));
  }
}

TomlFields::TomlFields(std::string file, FieldLines& lines, const toml::table& table,
                       std::string name)
    : file_(std::move(file)), lines_(lines), table_(table), name_(std::move(name)) {}

void TomlFields::allowOnly(std::initializer_list<std::string_view> known) const {
  for (auto&& [key, node] : table_) {
    bool ok = false;
    for (std::string_view k : known)
      ok = ok || key.str() == k;
    if (!ok) {
      std::string list;
      for (std::string_view k : known)
        list += (list.empty() ? "" : ", ") + std::string(k);
      fail(node, field(key.str()), fmt::format("unknown key (expected one of: {})", list));
    }
  }
}

const toml::node* TomlFields::find(std::string_view key, bool required) const {
  const toml::node* n = table_.get(key);
  if (n == nullptr && required)
    throw InputError(file_, name_.empty() ? 0 : lineOfNode(table_), field(key),
                     "missing required key");
  if (n != nullptr)
    lines_[field(key)] = lineOfNode(*n);
  return n;
}

const toml::table* TomlFields::table(std::string_view key, bool required) const {
  const toml::node* n = table_.get(key);
  if (n == nullptr) {
    if (required)
      throw InputError(file_, 0, field(key), "missing required table");
    return nullptr;
  }
  if (!n->is_table())
    fail(*n, field(key), fmt::format("must be a table (got {})", typeName(*n)));
  lines_[field(key)] = lineOfNode(*n);
  return n->as_table();
}

double TomlFields::number(std::string_view key) const {
  return toNumber(*find(key, true), field(key));
}

std::optional<double> TomlFields::optionalNumber(std::string_view key) const {
  const toml::node* n = find(key, false);
  if (n == nullptr)
    return std::nullopt;
  return toNumber(*n, field(key));
}

double TomlFields::numberIn(std::string_view key, double lo, double hi, double fallback) const {
  const std::optional<double> v = optionalNumber(key);
  if (!v)
    return fallback;
  if (*v < lo || *v > hi)
    fail(*find(key, true), field(key),
         fmt::format("must be within [{:g}, {:g}] (got {:g})", lo, hi, *v));
  return *v;
}

dvec3 TomlFields::vec3(std::string_view key) const {
  const std::string f = field(key);
  const toml::array& a = array(*find(key, true), f, 3);
  return dvec3(toNumber(*a.get(0), f + "[0]"), toNumber(*a.get(1), f + "[1]"),
               toNumber(*a.get(2), f + "[2]"));
}

std::optional<dvec3> TomlFields::optionalVec3(std::string_view key) const {
  if (table_.get(key) == nullptr)
    return std::nullopt;
  return vec3(key);
}

std::optional<dvec2> TomlFields::optionalVec2(std::string_view key) const {
  const toml::node* n = find(key, false);
  if (n == nullptr)
    return std::nullopt;
  const std::string f = field(key);
  const toml::array& a = array(*n, f, 2);
  return dvec2(toNumber(*a.get(0), f + "[0]"), toNumber(*a.get(1), f + "[1]"));
}

glm::ivec2 TomlFields::intPair(std::string_view key, int64_t lo, int64_t hi) const {
  const std::string f = field(key);
  const toml::array& a = array(*find(key, true), f, 2);
  glm::ivec2 r;
  for (int i = 0; i < 2; ++i) {
    const toml::node& n = *a.get(static_cast<size_t>(i));
    const std::string fi = f + "[" + std::to_string(i) + "]";
    if (!n.is_integer())
      fail(n, fi, fmt::format("must be an integer (got {})", typeName(n)));
    const int64_t v = n.as_integer()->get();
    if (v < lo || v > hi)
      fail(n, fi, fmt::format("must be within [{}, {}] (got {})", lo, hi, v));
    r[i] = static_cast<int>(v);
  }
  return r;
}

std::optional<int64_t> TomlFields::optionalInteger(std::string_view key, int64_t lo,
                                                   int64_t hi) const {
  const toml::node* n = find(key, false);
  if (n == nullptr)
    return std::nullopt;
  if (!n->is_integer())
    fail(*n, field(key), fmt::format("must be an integer (got {})", typeName(*n)));
  const int64_t v = n->as_integer()->get();
  if (v < lo || v > hi)
    fail(*n, field(key), fmt::format("must be within [{}, {}] (got {})", lo, hi, v));
  return v;
}

std::optional<std::string> TomlFields::optionalString(std::string_view key) const {
  const toml::node* n = find(key, false);
  if (n == nullptr)
    return std::nullopt;
  if (!n->is_string())
    fail(*n, field(key), fmt::format("must be a string (got {})", typeName(*n)));
  return n->as_string()->get();
}

void TomlFields::fail(const toml::node& n, const std::string& f, const std::string& why) const {
  failAt(file_, n, f, why);
}

std::string TomlFields::field(std::string_view key) const {
  return name_.empty() ? std::string(key) : name_ + "." + std::string(key);
}

const toml::array& TomlFields::array(const toml::node& n, const std::string& f,
                                     size_t count) const {
  const toml::array* a = n.as_array();
  if (a == nullptr || a->size() != count)
    fail(n, f,
         fmt::format("must be an array of {} numbers (got {})", count,
                     a ? fmt::format("{} elements", a->size()) : typeName(n)));
  return *a;
}

double TomlFields::toNumber(const toml::node& n, const std::string& f) const {
  double v = 0.0;
  if (n.is_integer())
    v = static_cast<double>(n.as_integer()->get());
  else if (n.is_floating_point())
    v = n.as_floating_point()->get();
  else
    fail(n, f, fmt::format("must be a number (got {})", typeName(n)));
  if (!std::isfinite(v))
    fail(n, f, fmt::format("must be finite (got {})", v));
  if (std::abs(v) > maxMagnitude)
    fail(n, f, fmt::format("must be at most {:g} in absolute value (got {:g})", maxMagnitude, v));
  return v;
}

} // namespace projection
