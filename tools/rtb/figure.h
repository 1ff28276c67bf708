// rtb figure: the figures of the set-up for a site (figures/setup_figures.h), each as SVG,
// PDF and PNG, and the numbers they show.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rtb {

struct FigureRequest {
  std::string site;             // empty: the built-in site
  std::vector<std::string> set; // --set TABLE.KEY=VALUE overrides, as rtb explain takes them
  std::string out = "out";      // the directory the files go to
  std::optional<int> row;       // the depth figure's projector row; none: the middle
  double dpi = 150;             // of the PNGs
};

// Writes <out>/<figure>.svg, .pdf and .png for every figure the site has, all or nothing,
// and returns what to print: the files and each figure's values. Throws
// projection::InputError for a bad site, --set, --row, --dpi or --out.
std::string runFigure(const FigureRequest& request);

} // namespace rtb
