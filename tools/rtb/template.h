// rtb template: the digitiser template drawn to print (PDF, SVG or PNG, with cairo in
// figures/), and its icons as JSON.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include <scene/interaction.h>

namespace rtb {

struct TemplateRequest {
  std::string templateFile; // empty: the built-in templates/gustavianum.toml
  std::string site;         // the table on the gallery map; empty: the built-in site
  std::string out;          // PDF, SVG or PNG by its extension; empty: none
  bool json = false;        // print the icons as JSON
  double dpi = 150;         // of a PNG
};

// {"size_mm": [w, h], "icons": [{"name", "kind", and the fields of the kind}, ...]}.
nlohmann::ordered_json templateJson(const scene::DigitiserTemplate& tpl);

// Draws the sheet (when out is set) and returns what to print: the JSON with --json, else
// a one-line summary. Throws projection::InputError for a bad template, site or --out.
std::string runTemplate(const TemplateRequest& request);

} // namespace rtb
