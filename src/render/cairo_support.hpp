#pragma once
/// @file cairo_support.hpp
/// Internal to the render module: the Cairo plumbing every picture shares (owning pointers, PNG
/// bytes into a string, chart text). Not installed.

#include <cairo.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

namespace arplace::render::cairo_support {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

/// cairo_surface_write_to_png_stream's callback: appends the bytes to the std::string `closure`.
inline cairo_status_t appendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

/// Chart text in DejaVu Sans with its left edge at x - anchor * width (anchor 0 left, 0.5 centred,
/// 1 right) and its baseline at y. Leaves no current point behind (cairo_show_text moves it to the
/// end of the text, and a later path would start with a line from there).
inline void chartText(cairo_t* cr, const std::string& s, double x, double y, double size, double anchor = 0.0,
                      bool bold = false) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  cairo_move_to(cr, x - ext.x_bearing - anchor * ext.width, y);
  cairo_show_text(cr, s.c_str());
  cairo_new_path(cr);
}

/// An axis tick label with as many decimals as the tick step needs ("-0" printed as "0").
inline std::string tickLabel(double v, double step) {
  char buf[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::fabs(v) < 1e-9 * step ? 0.0 : v);
  return buf;
}

}  // namespace arplace::render::cairo_support
