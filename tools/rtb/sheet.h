// Figure sheets and line plots drawn with cairo: images placed on a page with captions
// (PNG), and plots of series against a logarithmic or linear x axis (SVG and PNG).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <reference/image.h>

namespace rtb {

// A white page of images and captions, written as PNG.
class Sheet {
public:
  Sheet(int width, int height);
  ~Sheet();
  Sheet(const Sheet&) = delete;
  Sheet& operator=(const Sheet&) = delete;
  // The image (rows bottom-up, as reference::Image holds them) with its top-left corner
  // at (x, y), scaled by `scale`.
  void image(const reference::Image& image, double x, double y, double scale = 1.0);
  // Text with its baseline starting at (x, y), in pixels.
  void text(const std::string& text, double x, double y, double size = 14.0, bool bold = false);
  // Throws std::runtime_error when cairo cannot write the file.
  void writePng(const std::string& path) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct PlotSeries {
  std::string name;
  std::vector<double> x, y; // a point that is not finite breaks the line
  std::array<double, 3> rgb{0, 0, 0};
  bool dashed = false;
};

struct PlotPanel {
  std::string title, xLabel, yLabel;
  bool logX = false;
  double xMin = 0, xMax = 1, yMin = 0, yMax = 1;
  std::vector<PlotSeries> series;
};

// Panels side by side, each `panelWidth` x `panelHeight` points, one legend under them
// (the series of the first panel). Throws std::runtime_error when a file cannot be
// written.
void writePlot(const std::vector<PlotPanel>& panels, const std::string& svgPath,
               const std::string& pngPath, double panelWidth = 330, double panelHeight = 260);

} // namespace rtb
