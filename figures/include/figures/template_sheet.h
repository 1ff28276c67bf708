// The digitiser template drawn to print and affix to the tablet (paper Fig. 8): every icon
// of a scene::DigitiserTemplate at its size on the sheet, the mathematical lines of
// reference in green, the strokes' directions as arrows, the capture bands dashed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <figures/canvas.h>
#include <glm/glm.hpp>

#include <projection/viewing.h>
#include <scene/interaction.h>

namespace figures {

// The table on the gallery map: the site's window seen from above.
struct TableOnMap {
  glm::dvec2 centreSite{0.0};  // site frame x, y (metres)
  glm::dvec2 upSite{0.0, 1.0}; // the window's up, seen from above
  glm::dvec2 sizeM{0.6, 1.6};  // width (across h), height (along up)
};
// The table of a site's window.
TableOnMap tableOf(const projection::ViewingInput& window);

// Draws `tpl` at its size to `path` in `format` (PNG at `dpi`), the gallery map with the
// table on it. Throws std::runtime_error when the file cannot be written.
void drawTemplate(const scene::DigitiserTemplate& tpl, const std::string& path, Format format,
                  double dpi = 150, const TableOnMap& table = {});

// The sheet as an image in memory at `dpi` (what the installation's template window shows):
// RGBA8 packed as raster::packRgba8, rows top-down.
struct SheetImage {
  int width = 0, height = 0;
  std::vector<uint32_t> rgba;
};
SheetImage templateImage(const scene::DigitiserTemplate& tpl, double dpi,
                         const TableOnMap& table = {});

} // namespace figures
