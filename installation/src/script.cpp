#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <installation/script.h>
#include <nlohmann/json.hpp>

#include <projection/errors.h>
#include <projection/input.h>

namespace installation {

std::vector<scene::PenSample> parseScript(std::string_view text, const std::string& file) {
  std::vector<scene::PenSample> samples;
  int line = 0;
  size_t at = 0;
  while (at < text.size()) {
    const size_t end = std::min(text.find('\n', at), text.size());
    const std::string_view row = text.substr(at, end - at);
    at = end + 1;
    ++line;
    if (row.find_first_not_of(" \t\r") == std::string_view::npos)
      continue;
    auto bad = [&](const std::string& field, const std::string& why) {
      throw projection::InputError(file, line, field, why);
    };
    const nlohmann::json j = nlohmann::json::parse(row, nullptr, false);
    if (j.is_discarded())
      bad("", "not a JSON line");
    if (!j.is_object())
      bad("", "expected an object {\"t\", \"x_mm\", \"y_mm\", \"down\"}");
    for (const auto& [key, value] : j.items())
      if (key != "t" && key != "x_mm" && key != "y_mm" && key != "down")
        bad(key, "unknown key (expected t, x_mm, y_mm, down)");
    auto number = [&](const char* key, double lo, double hi) {
      if (!j.contains(key))
        bad(key, "missing");
      const nlohmann::json& v = j.at(key);
      if (!v.is_number())
        bad(key, fmt::format("must be a number (got {})", v.type_name()));
      const double x = v.get<double>();
      if (!std::isfinite(x) || x < lo || x > hi)
        bad(key, fmt::format("must be within [{:g}, {:g}] (got {:g})", lo, hi, x));
      return x;
    };
    scene::PenSample s;
    s.t = number("t", 0.0, kMaxScriptSeconds);
    s.mm.x = number("x_mm", -scene::kMaxSheetMm, scene::kMaxSheetMm);
    s.mm.y = number("y_mm", -scene::kMaxSheetMm, scene::kMaxSheetMm);
    if (!j.contains("down"))
      bad("down", "missing");
    if (!j.at("down").is_boolean())
      bad("down", fmt::format("must be true or false (got {})", j.at("down").type_name()));
    s.down = j.at("down").get<bool>();
    if (!samples.empty() && s.t < samples.back().t)
      bad("t", fmt::format("goes back in time ({:g} after {:g})", s.t, samples.back().t));
    if (samples.size() == kMaxScriptSamples)
      bad("", fmt::format("more than {} samples", kMaxScriptSamples));
    samples.push_back(s);
  }
  return samples;
}

std::vector<scene::PenSample> loadScript(const std::string& path) {
  return parseScript(projection::readInputFile(path, "script", kMaxScriptBytes), path);
}

RandomStrokes::RandomStrokes(const scene::DigitiserTemplate& sheet, uint64_t seed)
    : sheet_(&sheet), rng_(seed) {
  if (sheet.icons.empty())
    throw std::invalid_argument("installation::RandomStrokes: the template has no icon");
}

double RandomStrokes::unit() {
  return double(rng_() >> 11) * 0x1p-53; // the same on every standard library
}

scene::PenSample RandomStrokes::next() {
  t_ += 0.004 + 0.02 * unit();
  if (icon_ && left_ == 0) { // the pen lifted where the stroke's last sample was
    icon_ = nullptr;
    return {t_, last_, false};
  }
  if (!icon_) { // a new stroke
    icon_ = &sheet_->icons[rng_() % sheet_->icons.size()];
    left_ = 1 + int(rng_() % 12);
  }
  --left_;
  const scene::TemplateIcon& ic = *icon_;
  glm::dvec2 p;
  if (rng_() % 10 == 0) {
    const double x = unit(), y = unit();
    p = glm::dvec2(x * (sheet_->sizeMm.x + 40.0) - 20.0, y * (sheet_->sizeMm.y + 40.0) - 20.0);
  } else if (ic.kind == scene::IconKind::Peel || ic.kind == scene::IconKind::Lateral) {
    const double along = unit(), dx = unit() - 0.5, dy = unit() - 0.5;
    p = ic.start + along * (ic.end - ic.start) + glm::dvec2(dx, dy) * ic.captureMm;
  } else {
    const double dx = unit() - 0.5, dy = unit() - 0.5;
    p = ic.centre + glm::dvec2(dx, dy) * 2.0 * ic.radiusMm;
  }
  last_ = p;
  return {t_, p, true};
}

} // namespace installation
