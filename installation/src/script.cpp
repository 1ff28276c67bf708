#include <cmath>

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

} // namespace installation
