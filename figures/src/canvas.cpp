#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <figures/canvas.h>
#include <fmt/format.h>
#include <fontconfig/fontconfig.h>

namespace figures {
namespace {

constexpr double kPointsPerMm = 72.0 / 25.4;

void check(cairo_status_t status, const std::string& what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(fmt::format("{}: {}", what, cairo_status_to_string(status)));
}

} // namespace

void releaseStaticData() {
  cairo_debug_reset_static_data(); // cairo's font faces and maps, holding fontconfig's patterns
  FcFini();
}

std::optional<Format> formatOf(std::string_view path) {
  const size_t dot = path.rfind('.');
  if (dot == std::string_view::npos)
    return std::nullopt;
  std::string ext(path.substr(dot));
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".pdf")
    return Format::Pdf;
  if (ext == ".svg")
    return Format::Svg;
  if (ext == ".png")
    return Format::Png;
  return std::nullopt;
}

std::string_view extensionOf(Format format) {
  switch (format) {
  case Format::Pdf:
    return ".pdf";
  case Format::Svg:
    return ".svg";
  case Format::Png:
    return ".png";
  }
  return "";
}

struct Canvas::Impl {
  std::string path;
  Format format = Format::Png;
  double heightMm = 0, widthMm = 0;
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  bool finished = false;
  // Set when a non-finite coordinate or size was drawn: cairo would draw it silently (or
  // not at all); finish() reports it instead.
  bool nonFinite = false;
  void note(glm::dvec2 p) { nonFinite = nonFinite || !std::isfinite(p.x) || !std::isfinite(p.y); }
  void note(double x) { nonFinite = nonFinite || !std::isfinite(x); }

  // Sheet mm (y up) to the cairo user space (mm, y down).
  void moveTo(glm::dvec2 p) {
    note(p);
    cairo_move_to(cr, p.x, heightMm - p.y);
  }
  void lineTo(glm::dvec2 p) {
    note(p);
    cairo_line_to(cr, p.x, heightMm - p.y);
  }
  // Selects the sans-serif font at `size` (mm) and returns how wide `t` is drawn in it.
  double selectFont(const std::string& t, double size, bool bold) const {
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr, t.c_str(), &e);
    return e.x_advance;
  }
  void colour(Rgb c) const { cairo_set_source_rgb(cr, c.r, c.g, c.b); }
  void pen(double width, double dash) const {
    cairo_set_line_width(cr, width);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    if (dash > 0) {
      const double d[] = {dash, dash};
      cairo_set_dash(cr, d, 2, 0);
    } else {
      cairo_set_dash(cr, nullptr, 0, 0);
    }
  }
  // The sheet angle (degrees counter-clockwise from up) of a point on a circle.
  glm::dvec2 onCircle(glm::dvec2 c, double r, double deg) const {
    const double a = deg * std::numbers::pi / 180.0;
    return c + r * glm::dvec2(-std::sin(a), std::cos(a));
  }
};

Canvas::Canvas(const std::string& path, Format format, glm::dvec2 sizeMm, double dpi)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.format = format;
  m.heightMm = sizeMm.y;
  m.widthMm = sizeMm.x;
  double scale = kPointsPerMm;
  switch (format) {
  case Format::Pdf:
    m.surface =
        cairo_pdf_surface_create(path.c_str(), sizeMm.x * kPointsPerMm, sizeMm.y * kPointsPerMm);
    break;
  case Format::Svg:
    m.surface =
        cairo_svg_surface_create(path.c_str(), sizeMm.x * kPointsPerMm, sizeMm.y * kPointsPerMm);
    break;
  case Format::Png:
    scale = dpi / 25.4;
    m.surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24,
                                           static_cast<int>(std::lround(sizeMm.x * scale)),
                                           static_cast<int>(std::lround(sizeMm.y * scale)));
    break;
  }
  check(cairo_surface_status(m.surface), path);
  m.cr = cairo_create(m.surface);
  cairo_scale(m.cr, scale, scale);
  cairo_set_source_rgb(m.cr, 1, 1, 1);
  cairo_paint(m.cr);
}

Canvas::Canvas(glm::dvec2 sizeMm, double dpi) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.format = Format::Png;
  m.heightMm = sizeMm.y;
  m.widthMm = sizeMm.x;
  const double scale = dpi / 25.4;
  m.surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24,
                                         static_cast<int>(std::lround(sizeMm.x * scale)),
                                         static_cast<int>(std::lround(sizeMm.y * scale)));
  check(cairo_surface_status(m.surface), "an image in memory");
  m.cr = cairo_create(m.surface);
  cairo_scale(m.cr, scale, scale);
  cairo_set_source_rgb(m.cr, 1, 1, 1);
  cairo_paint(m.cr);
}

std::vector<uint32_t> Canvas::pixels(int& width, int& height) {
  Impl& m = *impl_;
  cairo_surface_flush(m.surface);
  width = cairo_image_surface_get_width(m.surface);
  height = cairo_image_surface_get_height(m.surface);
  const int stride = cairo_image_surface_get_stride(m.surface);
  const unsigned char* data = cairo_image_surface_get_data(m.surface);
  std::vector<uint32_t> out(static_cast<size_t>(width) * static_cast<size_t>(height));
  for (int y = 0; y < height; ++y) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * stride);
    for (int x = 0; x < width; ++x) {
      const uint32_t p = row[x]; // 0x00RRGGBB
      out[static_cast<size_t>(y) * width + x] =
          ((p >> 16) & 0xFFu) | (p & 0xFF00u) | ((p & 0xFFu) << 16) | 0xFF000000u;
    }
  }
  return out;
}

Canvas::~Canvas() {
  cairo_destroy(impl_->cr);
  cairo_surface_destroy(impl_->surface);
}

void Canvas::polyline(const std::vector<glm::dvec2>& pts, Rgb c, double width, bool closed,
                      double dash) {
  if (pts.empty())
    return;
  impl_->moveTo(pts[0]);
  for (size_t i = 1; i < pts.size(); ++i)
    impl_->lineTo(pts[i]);
  if (closed)
    cairo_close_path(impl_->cr);
  impl_->colour(c);
  impl_->pen(width, dash);
  cairo_stroke(impl_->cr);
}

void Canvas::polygon(const std::vector<glm::dvec2>& pts, Rgb fill, Rgb stroke, double width) {
  if (pts.empty())
    return;
  impl_->moveTo(pts[0]);
  for (size_t i = 1; i < pts.size(); ++i)
    impl_->lineTo(pts[i]);
  cairo_close_path(impl_->cr);
  impl_->colour(fill);
  cairo_fill_preserve(impl_->cr);
  impl_->colour(stroke);
  impl_->pen(width, 0);
  cairo_stroke(impl_->cr);
}

void Canvas::circle(glm::dvec2 c, double r, Rgb stroke, double width, double dash) {
  cairo_new_sub_path(impl_->cr);
  impl_->note(c);
  impl_->note(r);
  cairo_arc(impl_->cr, c.x, impl_->heightMm - c.y, r, 0, 2 * std::numbers::pi);
  impl_->colour(stroke);
  impl_->pen(width, dash);
  cairo_stroke(impl_->cr);
}

void Canvas::disc(glm::dvec2 c, double r, Rgb fill) {
  cairo_new_sub_path(impl_->cr);
  impl_->note(c);
  impl_->note(r);
  cairo_arc(impl_->cr, c.x, impl_->heightMm - c.y, r, 0, 2 * std::numbers::pi);
  impl_->colour(fill);
  cairo_fill(impl_->cr);
}

void Canvas::ring(glm::dvec2 c, double inner, double outer, Rgb fill) {
  cairo_t* cr = impl_->cr;
  cairo_save(cr);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
  cairo_new_sub_path(cr);
  cairo_arc(cr, c.x, impl_->heightMm - c.y, outer, 0, 2 * std::numbers::pi);
  cairo_new_sub_path(cr);
  cairo_arc(cr, c.x, impl_->heightMm - c.y, inner, 0, 2 * std::numbers::pi);
  impl_->colour(fill);
  cairo_fill(cr);
  cairo_restore(cr);
}

void Canvas::arrow(glm::dvec2 from, glm::dvec2 to, Rgb c, double width, double head) {
  polyline({from, to}, c, width);
  if (from == to)
    return; // no direction to point in
  const glm::dvec2 d = glm::normalize(to - from), n(-d.y, d.x);
  polygon({to, to - head * d + 0.45 * head * n, to - head * d - 0.45 * head * n}, c, c, width);
}

void Canvas::arcArrow(glm::dvec2 centre, double r, double fromDeg, double toDeg, Rgb c,
                      double width) {
  std::vector<glm::dvec2> pts;
  const int n = std::max(2, static_cast<int>(std::abs(toDeg - fromDeg) / 3.0));
  for (int i = 0; i <= n; ++i)
    pts.push_back(impl_->onCircle(centre, r, fromDeg + (toDeg - fromDeg) * i / n));
  polyline(pts, c, width);
  arrow(pts[pts.size() - 2], pts.back(), c, width);
}

glm::dvec2 Canvas::size() const {
  return {impl_->widthMm, impl_->heightMm};
}

double Canvas::textWidth(const std::string& t, double size, bool bold) const {
  return impl_->selectFont(t, size, bold);
}

void Canvas::text(const std::string& t, glm::dvec2 at, double size, Rgb c, double anchor,
                  bool bold) {
  impl_->note(at);
  const double width = impl_->selectFont(t, size, bold);
  impl_->colour(c);
  cairo_move_to(impl_->cr, at.x - anchor * width, impl_->heightMm - at.y);
  cairo_show_text(impl_->cr, t.c_str());
}

void Canvas::clip(const std::vector<glm::dvec2>& pts) {
  cairo_save(impl_->cr);
  if (!pts.empty()) {
    impl_->moveTo(pts[0]);
    for (size_t i = 1; i < pts.size(); ++i)
      impl_->lineTo(pts[i]);
    cairo_close_path(impl_->cr);
  }
  cairo_clip(impl_->cr);
}

void Canvas::unclip() {
  cairo_restore(impl_->cr);
}

void Canvas::finish() {
  Impl& m = *impl_;
  if (m.finished)
    return;
  m.finished = true;
  check(cairo_status(m.cr), m.path);
  if (m.nonFinite)
    throw std::runtime_error(fmt::format("{}: a non-finite coordinate was drawn",
                                         m.path.empty() ? "an image in memory" : m.path));
  if (m.path.empty()) // in memory
    return;
  if (m.format == Format::Png)
    check(cairo_surface_write_to_png(m.surface, m.path.c_str()), m.path);
  cairo_surface_finish(m.surface);
  check(cairo_surface_status(m.surface), m.path);
}

} // namespace figures
