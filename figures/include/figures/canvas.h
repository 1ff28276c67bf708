// A drawing in millimetres with y up (the sheet's own frame), written as PDF, SVG or PNG
// by cairo. What the figures of the project draw on.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace figures {

enum class Format { Pdf, Svg, Png };
// The format a file name asks for by its extension (.pdf, .svg, .png; any case), or
// nullopt.
std::optional<Format> formatOf(std::string_view path);
std::string_view extensionOf(Format format); // ".pdf", ...

struct Rgb {
  double r = 0, g = 0, b = 0;
};

// Releases what cairo and fontconfig keep for the process's life (font caches): for leak
// checkers, at exit, when no cairo object is alive any more (rtb calls it last).
void releaseStaticData();

class Canvas {
public:
  // A page of size_mm written to `path` (PNG at `dpi`). Throws std::runtime_error when
  // cairo cannot make the surface.
  Canvas(const std::string& path, Format format, glm::dvec2 sizeMm, double dpi = 150);
  // A page of size_mm in memory, at `dpi` (read back with pixels()).
  Canvas(glm::dvec2 sizeMm, double dpi);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  // Paths, in mm; widths in mm.
  void polyline(const std::vector<glm::dvec2>& points, Rgb colour, double width,
                bool closed = false, double dash = 0);
  void polygon(const std::vector<glm::dvec2>& points, Rgb fill, Rgb stroke, double width);
  void circle(glm::dvec2 centre, double radius, Rgb stroke, double width, double dash = 0);
  void disc(glm::dvec2 centre, double radius, Rgb fill);
  // An annulus between two radii, filled.
  void ring(glm::dvec2 centre, double inner, double outer, Rgb fill);
  // A line with an arrow head at its end.
  void arrow(glm::dvec2 from, glm::dvec2 to, Rgb colour, double width, double head = 3);
  // An arc (degrees counter-clockwise from the sheet's up) with an arrow head at its end.
  void arcArrow(glm::dvec2 centre, double radius, double fromDeg, double toDeg, Rgb colour,
                double width);
  // The page's size, mm.
  glm::dvec2 size() const;
  // How wide `text` is drawn at `size` mm, mm.
  double textWidth(const std::string& text, double size, bool bold = false) const;
  // Text of `size` mm; anchor: 0 left, 0.5 centred, 1 right of (x, y) (the baseline).
  void text(const std::string& text, glm::dvec2 at, double size, Rgb colour = {}, double anchor = 0,
            bool bold = false);
  // Draws only inside `polygon` until unclip() (nested clips intersect).
  void clip(const std::vector<glm::dvec2>& polygon);
  void unclip();
  // Writes the file (PNG; PDF and SVG are written as they are drawn) and closes it.
  // Throws std::runtime_error naming the path when cairo reports an error.
  void finish();

  // An in-memory page's pixels, RGBA8 packed as raster::packRgba8 (red in the low byte),
  // rows top-down.
  std::vector<uint32_t> pixels(int& width, int& height);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace figures
