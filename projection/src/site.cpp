#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include <projection/errors.h>
#include <projection/site.h>

namespace projection {
namespace {

int lineOfNode(const toml::node& n) {
  return static_cast<int>(n.source().begin.line);
}

// Reads one table of the site, field by field, remembering where each field was.
class TableReader {
public:
  TableReader(Site& site, const toml::table& table, std::string name)
      : site_(site), table_(table), name_(std::move(name)) {}

  // Every key of the table must be one of `known`.
  void allowOnly(std::initializer_list<std::string_view> known) const {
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

  const toml::node* find(std::string_view key, bool required) const {
    const toml::node* n = table_.get(key);
    if (n == nullptr && required)
      throw InputError(site_.file, lineOfNode(table_), field(key), "missing required key");
    if (n != nullptr)
      site_.lines[field(key)] = lineOfNode(*n);
    return n;
  }

  double number(std::string_view key) const { return toNumber(*find(key, true), field(key)); }
  std::optional<double> optionalNumber(std::string_view key) const {
    const toml::node* n = find(key, false);
    if (n == nullptr)
      return std::nullopt;
    return toNumber(*n, field(key));
  }

  dvec3 vec3(std::string_view key) const {
    const std::string f = field(key);
    const toml::array& a = array(*find(key, true), f, 3);
    return dvec3(toNumber(*a.get(0), f + "[0]"), toNumber(*a.get(1), f + "[1]"),
                 toNumber(*a.get(2), f + "[2]"));
  }

  std::optional<dvec2> optionalVec2(std::string_view key) const {
    const toml::node* n = find(key, false);
    if (n == nullptr)
      return std::nullopt;
    const std::string f = field(key);
    const toml::array& a = array(*n, f, 2);
    return dvec2(toNumber(*a.get(0), f + "[0]"), toNumber(*a.get(1), f + "[1]"));
  }

  glm::ivec2 resolution(std::string_view key) const {
    const std::string f = field(key);
    const toml::array& a = array(*find(key, true), f, 2);
    glm::ivec2 r;
    for (int i = 0; i < 2; ++i) {
      const toml::node& n = *a.get(static_cast<size_t>(i));
      const std::string fi = f + "[" + std::to_string(i) + "]";
      if (!n.is_integer())
        fail(n, fi, fmt::format("must be an integer (got {})", typeName(n)));
      const int64_t v = n.as_integer()->get();
      if (v < 1 || v > kMaxResolution)
        fail(n, fi, fmt::format("must be within [1, {}] (got {})", kMaxResolution, v));
      r[i] = static_cast<int>(v);
    }
    return r;
  }

  std::optional<std::string> optionalString(std::string_view key) const {
    const toml::node* n = find(key, false);
    if (n == nullptr)
      return std::nullopt;
    if (!n->is_string())
      fail(*n, field(key), fmt::format("must be a string (got {})", typeName(*n)));
    return n->as_string()->get();
  }

  [[noreturn]] void fail(const toml::node& n, const std::string& f, const std::string& why) const {
    throw InputError(site_.file, lineOfNode(n), f, why);
  }

  std::string field(std::string_view key) const { return name_ + "." + std::string(key); }

private:
  static std::string typeName(const toml::node& n) {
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

  const toml::array& array(const toml::node& n, const std::string& f, size_t count) const {
    const toml::array* a = n.as_array();
    if (a == nullptr || a->size() != count)
      fail(n, f,
           fmt::format("must be an array of {} numbers (got {})", count,
                       a ? fmt::format("{} elements", a->size()) : typeName(n)));
    return *a;
  }

  double toNumber(const toml::node& n, const std::string& f) const {
    double v = 0.0;
    if (n.is_integer())
      v = static_cast<double>(n.as_integer()->get());
    else if (n.is_floating_point())
      v = n.as_floating_point()->get();
    else
      fail(n, f, fmt::format("must be a number (got {})", typeName(n)));
    if (!std::isfinite(v))
      fail(n, f, fmt::format("must be finite (got {})", v));
    if (std::abs(v) > kMaxMagnitude)
      fail(n, f,
           fmt::format("must be at most {:g} in absolute value (got {:g})", kMaxMagnitude, v));
    return v;
  }

  Site& site_;
  const toml::table& table_;
  std::string name_;
};

const toml::table* subTable(const Site& site, const toml::table& root, std::string_view name,
                            bool required) {
  const toml::node* n = root.get(name);
  if (n == nullptr) {
    if (required)
      throw InputError(site.file, 0, std::string(name), "missing required table");
    return nullptr;
  }
  if (!n->is_table())
    throw InputError(site.file, lineOfNode(*n), std::string(name), "must be a table");
  return n->as_table();
}

} // namespace

int Site::lineOf(std::string_view field) const {
  auto it = lines.find(field);
  if (it != lines.end())
    return it->second;
  // A derived field ("window.up" checked against the normal) falls back to its table.
  auto table = lines.find(field.substr(0, field.find('.')));
  return table != lines.end() ? table->second : 0;
}

Site parseSite(std::string_view text, const std::string& file) {
  Site site;
  site.file = file;
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, static_cast<int>(e.source().begin.line), "",
                     fmt::format("malformed TOML: {}", e.description()));
  }
  for (auto&& [key, node] : root) {
    const std::string_view k = key.str();
    if (k != "window" && k != "viewer" && k != "frustum" && k != "projector")
      throw InputError(file, lineOfNode(node), std::string(k),
                       "unknown table (expected window, viewer, frustum, projector)");
    site.lines[std::string(k)] = lineOfNode(node);
  }

  TableReader window(site, *subTable(site, root, "window", true), "window");
  window.allowOnly({"centre", "normal", "up", "width", "height"});
  site.viewing.window.centre = window.vec3("centre");
  site.viewing.window.normal = window.vec3("normal");
  site.viewing.window.up = window.vec3("up");
  site.viewing.window.width = window.number("width");
  site.viewing.window.height = window.number("height");

  TableReader viewer(site, *subTable(site, root, "viewer", true), "viewer");
  viewer.allowOnly({"eye"});
  site.viewing.eye = viewer.vec3("eye");

  TableReader frustum(site, *subTable(site, root, "frustum", true), "frustum");
  frustum.allowOnly({"far", "near"});
  site.viewing.farDistance = frustum.number("far");
  site.viewing.nearDistance = frustum.optionalNumber("near");

  if (const toml::table* pt = subTable(site, root, "projector", false)) {
    TableReader proj(site, *pt, "projector");
    proj.allowOnly({"position", "look_at", "up_hint", "throw_ratio", "lens_shift", "resolution",
                    "keystone", "z_row"});
    Projector p;
    p.position = proj.vec3("position");
    p.lookAt = proj.vec3("look_at");
    p.upHint = proj.vec3("up_hint");
    p.throwRatio = proj.number("throw_ratio");
    p.lensShift = proj.optionalVec2("lens_shift").value_or(dvec2(0.0));
    p.resolution = proj.resolution("resolution");
    site.projector = p;
    site.keystone = KeystoneMode::Exact;
    if (auto mode = proj.optionalString("keystone")) {
      auto parsed = parseKeystoneMode(*mode);
      if (!parsed)
        proj.fail(*pt->get("keystone"), "projector.keystone",
                  fmt::format("unknown mode \"{}\" (expected exact, paper, paper-printed or none)",
                              *mode));
      site.keystone = *parsed;
    }
    if (auto z = proj.optionalString("z_row")) {
      auto parsed = parseZRow(*z);
      if (!parsed)
        proj.fail(
            *pt->get("z_row"), "projector.z_row",
            fmt::format("unknown z row \"{}\" (expected paper, normalised or near-exact)", *z));
      site.zRow = *parsed;
    }
  }
  return site;
}

Site loadSite(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path, 0, "", fmt::format("cannot open site file ({})", std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad())
    throw InputError(path, 0, "", "cannot read site file");
  return parseSite(text.str(), path);
}

Site defaultSite() {
  return parseSite(defaultSiteText(), std::string(kDefaultSiteName));
}

SiteProjection projectSite(const Site& site) {
  SiteProjection sp{site, {}, std::nullopt, {}, dmat4(1.0)};
  try {
    sp.viewing = computeViewing(site.viewing);
    if (site.projector)
      sp.projector.emplace(*site.projector);
    sp.keystone = computeKeystone(site.keystone, site.zRow, sp.viewing,
                                  sp.projector ? &*sp.projector : nullptr);
  } catch (const SetupError& e) {
    throw InputError(site.file, site.lineOf(e.field()), e.field(), e.reason());
  }
  sp.clipFromWorld = sp.keystone.matrix * sp.viewing.clipFromView * sp.viewing.viewFromWorld;
  return sp;
}

} // namespace projection
