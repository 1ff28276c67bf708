// The figures of the set-up (docs/projection.md, docs/keystone.md), drawn for any site:
//  1. "setup":   the set-up in 3D from an overview camera: the window with C, n, u, h; VP,
//                P and d; C1, C2, C3; the frustum through the corners with its near and
//                far; the projector PS with its optical axis o, its light pyramid and its
//                footprint on the window plane;
//  2. "side":    the tilted projector seen along h: D, alpha, and a window point y along u
//                from the axis hit H with its parts y sin(alpha) along the axis and
//                y cos(alpha) across it (eq. 13);
//  3. "prewarp": the image the projector is given (the window pre-warped by K) beside what
//                it lights on the window plane;
//  4. "depth":   along one projector image row (and the middle column), where the frustum's
//                near and far planes land in NDC z, and the distances clipped as near and
//                far, under each z row.
// Every 3D point is placed by the projection library: the overview through a frustum
// matrix of its own (projection::frustumMatrix), the pre-warped image through the site's
// clipFromWorld, the footprint through the projector model. Labels use the paper's symbols.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <figures/canvas.h>
#include <glm/glm.hpp>

#include <projection/site.h>

namespace figures {

// A labelled point of a figure: where on the page (mm, y up) the thing the label names is
// drawn. Tests hold the drawing to the projection library through these.
struct Mark {
  std::string label;
  glm::dvec2 at{0.0};
};

struct SetupFigure {
  std::string name;  // "setup", "side", "prewarp", "depth": the files' stem
  std::string title; // printed at the top of the page
  glm::dvec2 sizeMm{0.0};
  std::vector<Mark> marks;
  // Numbers the figure shows, "name = value" (rtb figure prints them).
  std::vector<std::string> values;
  std::function<void(Canvas&)> draw;
  // The mark of `label`; throws std::out_of_range when the figure has none.
  const Mark& mark(std::string_view label) const;
};

struct FigureOptions {
  std::optional<int>
      row; // the projector image row (0 at the bottom) of the depth figure; none: the middle
};

// One line of projector pixels (a row or a column) under one z row (the depth figure's
// data), sampled at every pixel centre: projection::depthAt at each; unbounded distances
// are +infinity, and a pixel where w' <= 0 has every value NaN.
struct DepthRow {
  projection::ZRow zRow = projection::ZRow::Paper;
  std::vector<double> column; // pixel centres along the line, i + 0.5
  std::vector<double> nearNdc, farNdc, effectiveNear, effectiveFar;
};
// The site keystone's x, y and w rows with each z row in turn (projection::withZRow); a z
// row that cannot be made for the keystone is left out. Needs a projector.
std::vector<DepthRow> depthAlongRow(const projection::SiteProjection& sp, int row);
// The same along a projector image column, from the bottom row up.
std::vector<DepthRow> depthAlongColumn(const projection::SiteProjection& sp, int column);

// The figures a site has: the overview always; the side view, the pre-warped image and the
// depth along a row only with a projector. Throws projection::InputError (naming "--row")
// when options.row is outside the projector's image.
std::vector<SetupFigure> setupFigures(const projection::SiteProjection& sp,
                                      const FigureOptions& options = {});

// Draws `figure` to `path` (PNG at `dpi`). Throws std::runtime_error when the file cannot
// be written.
void writeFigure(const SetupFigure& figure, const std::string& path, Format format,
                 double dpi = 150);

} // namespace figures
