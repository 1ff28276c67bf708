#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/format.h>
#include <rtb/sheet.h>

namespace rtb {
namespace {

void check(cairo_status_t status, const std::string& what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(fmt::format("cairo: {}: {}", what, cairo_status_to_string(status)));
}

} // namespace

struct Sheet::Impl {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
};

Sheet::Sheet(int width, int height) : impl_(std::make_unique<Impl>()) {
  impl_->surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  impl_->cr = cairo_create(impl_->surface);
  cairo_set_source_rgb(impl_->cr, 1, 1, 1);
  cairo_paint(impl_->cr);
}

Sheet::~Sheet() {
  cairo_destroy(impl_->cr);
  cairo_surface_destroy(impl_->surface);
}

void Sheet::image(const reference::Image& im, double x, double y, double scale) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, im.width, im.height);
  cairo_surface_flush(s);
  unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int r = 0; r < im.height; ++r) {
    auto* row = reinterpret_cast<uint32_t*>(data + size_t(r) * stride);
    for (int c = 0; c < im.width; ++c) {
      const uint32_t p = im.color[im.index(c, im.height - 1 - r)];     // rows bottom-up
      row[c] = ((p & 0xFF) << 16) | (p & 0xFF00) | ((p >> 16) & 0xFF); // 0x00RRGGBB
    }
  }
  cairo_surface_mark_dirty(s);
  cairo_t* cr = impl_->cr;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_scale(cr, scale, scale);
  cairo_set_source_surface(cr, s, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(s);
}

void Sheet::text(const std::string& t, double x, double y, double size, bool bold) {
  cairo_t* cr = impl_->cr;
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, t.c_str());
}

void Sheet::writePng(const std::string& path) const {
  check(cairo_surface_write_to_png(impl_->surface, path.c_str()), path);
}

namespace {

// Ticks of a logarithmic axis (1, 2, 5 per decade) or a linear one (about 5).
std::vector<double> ticks(double lo, double hi, bool log) {
  std::vector<double> t;
  if (log) {
    for (double d = std::pow(10.0, std::floor(std::log10(lo))); d <= hi * 1.0001; d *= 10)
      for (double m : {1.0, 2.0, 5.0})
        if (d * m >= lo * 0.9999 && d * m <= hi * 1.0001)
          t.push_back(d * m);
    return t;
  }
  const double raw = (hi - lo) / 5.0, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 1.5   ? mag
                      : raw / mag < 3.5 ? 2 * mag
                      : raw / mag < 7.5 ? 5 * mag
                                        : 10 * mag;
  for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-6; v += step)
    t.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  return t;
}

void drawPlot(cairo_t* cr, const std::vector<PlotPanel>& panels, double pw, double ph) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  const double left = 58, right = 14, top = 30, bottom = 46;
  for (size_t p = 0; p < panels.size(); ++p) {
    const PlotPanel& pn = panels[p];
    const double x0 = double(p) * pw + left, x1 = double(p + 1) * pw - right, y0 = top,
                 y1 = ph - bottom;
    auto X = [&](double x) {
      const double f = pn.logX ? std::log(x / pn.xMin) / std::log(pn.xMax / pn.xMin)
                               : (x - pn.xMin) / (pn.xMax - pn.xMin);
      return x0 + f * (x1 - x0);
    };
    auto Y = [&](double y) {
      return y1 - (std::clamp(y, pn.yMin, pn.yMax) - pn.yMin) / (pn.yMax - pn.yMin) * (y1 - y0);
    };
    cairo_set_line_width(cr, 0.6);
    cairo_set_font_size(cr, 10);
    for (double t : ticks(pn.xMin, pn.xMax, pn.logX)) {
      cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
      cairo_move_to(cr, X(t), y0);
      cairo_line_to(cr, X(t), y1);
      cairo_stroke(cr);
      const std::string s = fmt::format("{:g}", t);
      cairo_text_extents_t e;
      cairo_text_extents(cr, s.c_str(), &e);
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      cairo_move_to(cr, X(t) - e.width / 2, y1 + 14);
      cairo_show_text(cr, s.c_str());
    }
    for (double t : ticks(pn.yMin, pn.yMax, false)) {
      cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
      cairo_move_to(cr, x0, Y(t));
      cairo_line_to(cr, x1, Y(t));
      cairo_stroke(cr);
      const std::string s = fmt::format("{:g}", t);
      cairo_text_extents_t e;
      cairo_text_extents(cr, s.c_str(), &e);
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      cairo_move_to(cr, x0 - e.width - 5, Y(t) + 3.5);
      cairo_show_text(cr, s.c_str());
    }
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
    cairo_stroke(cr);
    cairo_set_font_size(cr, 12);
    cairo_text_extents_t e;
    cairo_text_extents(cr, pn.title.c_str(), &e);
    cairo_move_to(cr, (x0 + x1) / 2 - e.width / 2, y0 - 10);
    cairo_show_text(cr, pn.title.c_str());
    cairo_set_font_size(cr, 11);
    cairo_text_extents(cr, pn.xLabel.c_str(), &e);
    cairo_move_to(cr, (x0 + x1) / 2 - e.width / 2, y1 + 32);
    cairo_show_text(cr, pn.xLabel.c_str());
    cairo_save(cr);
    cairo_text_extents(cr, pn.yLabel.c_str(), &e);
    cairo_move_to(cr, x0 - 42, (y0 + y1) / 2 + e.width / 2);
    cairo_rotate(cr, -M_PI / 2);
    cairo_show_text(cr, pn.yLabel.c_str());
    cairo_restore(cr);
    cairo_save(cr);
    cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
    cairo_clip(cr);
    for (const PlotSeries& s : pn.series) {
      cairo_set_source_rgb(cr, s.rgb[0], s.rgb[1], s.rgb[2]);
      cairo_set_line_width(cr, 1.6);
      const double dash[] = {5.0, 3.0};
      cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
      bool open = false;
      for (size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.y[i])) {
          open = false;
          continue;
        }
        if (open)
          cairo_line_to(cr, X(s.x[i]), Y(s.y[i]));
        else
          cairo_move_to(cr, X(s.x[i]), Y(s.y[i]));
        open = true;
      }
      cairo_stroke(cr);
      cairo_set_dash(cr, dash, 0, 0);
      for (size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.y[i])) {
          cairo_arc(cr, X(s.x[i]), Y(s.y[i]), 1.8, 0, 2 * M_PI);
          cairo_fill(cr);
        }
    }
    cairo_restore(cr);
  }
  if (panels.empty())
    return;
  // The legend, under the panels.
  cairo_set_font_size(cr, 11);
  double x = left, y = ph + 8;
  for (const PlotSeries& s : panels[0].series) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.name.c_str(), &e);
    if (x + 34 + e.x_advance > pw * double(panels.size()))
      x = left, y += 18;
    cairo_set_source_rgb(cr, s.rgb[0], s.rgb[1], s.rgb[2]);
    cairo_set_line_width(cr, 1.6);
    const double dash[] = {5.0, 3.0};
    cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x + 26, y);
    cairo_stroke(cr);
    cairo_set_dash(cr, dash, 0, 0);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    cairo_move_to(cr, x + 31, y + 4);
    cairo_show_text(cr, s.name.c_str());
    x += 31 + e.x_advance + 18;
  }
}

} // namespace

void writePlot(const std::vector<PlotPanel>& panels, const std::string& svgPath,
               const std::string& pngPath, double pw, double ph) {
  const double width = pw * double(std::max<size_t>(1, panels.size())), height = ph + 50;
  cairo_surface_t* svg = cairo_svg_surface_create(svgPath.c_str(), width, height);
  cairo_t* cr = cairo_create(svg);
  drawPlot(cr, panels, pw, ph);
  cairo_destroy(cr);
  cairo_surface_finish(svg);
  const cairo_status_t svgStatus = cairo_surface_status(svg);
  cairo_surface_destroy(svg);
  check(svgStatus, svgPath);
  constexpr double kScale = 2.0; // the PNG at twice the points
  cairo_surface_t* png = cairo_image_surface_create(
      CAIRO_FORMAT_RGB24, int(std::ceil(width * kScale)), int(std::ceil(height * kScale)));
  cr = cairo_create(png);
  cairo_scale(cr, kScale, kScale);
  drawPlot(cr, panels, pw, ph);
  cairo_destroy(cr);
  const cairo_status_t pngStatus = cairo_surface_write_to_png(png, pngPath.c_str());
  cairo_surface_destroy(png);
  check(pngStatus, pngPath);
}

} // namespace rtb
