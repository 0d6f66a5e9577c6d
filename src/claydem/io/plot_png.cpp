#include "claydem/io/plot_png.h"
#include "claydem/io/png_write.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>

namespace claydem::io {

namespace {
double nice_step(double range) {
  const double raw = range / 6.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}
}  // namespace

void colour_of(double u, double& r, double& g, double& b) {
  u = std::clamp(u, 0.0, 1.0);
  r = u;
  g = 0.15 + 0.6 * u * (1.0 - u);
  b = 1.0 - u;
}

void plot_png(const Plot& plot_in, const std::string& path, int W, int H) {
  // a log axis: the same plot of log10 y, its ticks at whole decades
  Plot logged;
  if (plot_in.log_y) {
    logged = plot_in;
    auto lg = [](double y) { return y > 0.0 ? std::log10(y) : std::nan(""); };
    for (auto& s : logged.series)
      for (double& y : s.y) y = lg(y);
    for (auto& m : logged.markers)
      if (!m.vertical) m.y = lg(m.y);
  }
  const Plot& plot = plot_in.log_y ? logged : plot_in;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : plot.series)
    for (size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      x0 = std::min(x0, s.x[k]);
      x1 = std::max(x1, s.x[k]);
      y0 = std::min(y0, s.y[k]);
      y1 = std::max(y1, s.y[k]);
    }
  for (const auto& m : plot.markers) {
    x0 = std::min(x0, m.x);
    x1 = std::max(x1, m.x);
    if (!m.vertical) {
      y0 = std::min(y0, m.y);
      y1 = std::max(y1, m.y);
    }
  }
  const bool fixed_y = plot.y_hi > plot.y_lo && !plot.log_y;
  if (fixed_y) {
    y0 = plot.y_lo;
    y1 = plot.y_hi;
  }
  if (!(x1 > x0)) x1 = x0 + 1.0;
  if (!(y1 > y0)) y1 = y0 + 1.0;
  if (!plot.log_y && !fixed_y) y0 = std::min(y0, 0.0);
  x0 = std::min(x0, 0.0);
  const double xs = nice_step(x1 - x0),
               ys = plot.log_y ? std::max(1.0, nice_step(y1 - y0)) : nice_step(y1 - y0);
  x0 = std::floor(x0 / xs) * xs;
  x1 = std::ceil(x1 / xs) * xs;
  // a log axis over less than two decades: from the 1-2-5 tick under the data to the one
  // over it
  const bool fine_log = plot.log_y && y1 - y0 < 2.0;
  if (fine_log) {
    auto below = [](double v) {
      double best = std::floor(v);
      for (double m : {2.0, 5.0, 10.0})
        if (std::floor(v) + std::log10(m) <= v + 1e-12) best = std::floor(v) + std::log10(m);
      return best;
    };
    auto above = [](double v) {
      for (double m : {1.0, 2.0, 5.0, 10.0})
        if (std::floor(v) + std::log10(m) >= v - 1e-12) return std::floor(v) + std::log10(m);
      return std::floor(v) + 1.0;
    };
    y0 = below(y0);
    y1 = above(y1 + 0.02 * (y1 - y0));
  } else if (!fixed_y) {
    y0 = std::floor(y0 / ys) * ys;
    // 5 % headroom above the highest point (a negative top too: y1 * 1.05 would cut it off)
    y1 = std::ceil((y1 >= 0.0 ? y1 * 1.05 : y1 + 0.05 * (y1 - y0)) / ys) * ys;
  }
  const bool bar = !plot.colour_bar.label.empty();
  const double L = 105, R = bar ? 150 : 30, T = 50, B = 70;
  if (plot.equal_aspect) {  // widen the range of the axis with the larger scale
    const double sx = (x1 - x0) / (W - L - R), sy = (y1 - y0) / (H - T - B);
    if (sx > sy)
      y1 = y0 + sx * (H - T - B);
    else
      x1 = x0 + sy * (W - L - R);
  }
  auto X = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto Y = [&](double y) { return H - B - (y - y0) / (y1 - y0) * (H - T - B); };
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
  // (destroyed on every way out, an error of the writer included)
  const std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> owner(
      surf, cairo_surface_destroy);
  cairo_t* cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 14);
  char buf[64];
  // grid and ticks
  cairo_set_line_width(cr, 1.0);
  for (double x = x0; x <= x1 + 1e-9 * xs; x += xs) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, X(x), Y(y0));
    cairo_line_to(cr, X(x), Y(y1));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    std::snprintf(buf, sizeof buf, "%g", x);
    cairo_move_to(cr, X(x) - 10, Y(y0) + 20);
    cairo_show_text(cr, buf);
  }
  std::vector<double> yt;  // the y ticks (log10 of the values on a log axis)
  if (fine_log) {
    for (double e = std::floor(y0) - 1; e <= std::ceil(y1); e += 1.0)
      for (double m : {1.0, 2.0, 5.0}) {
        const double t = e + std::log10(m);
        if (t >= y0 - 1e-9 && t <= y1 + 1e-9) yt.push_back(t);
      }
  } else {
    for (double y = std::ceil(y0 / ys - 1e-9) * ys; y <= y1 + 1e-9 * ys; y += ys) yt.push_back(y);
  }
  for (double y : yt) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, X(x0), Y(y));
    cairo_line_to(cr, X(x1), Y(y));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    if (plot.log_y && fine_log)
      std::snprintf(buf, sizeof buf, "%.3g", std::pow(10.0, y));
    else if (plot.log_y)
      std::snprintf(buf, sizeof buf, "1e%g", y);
    else
      std::snprintf(buf, sizeof buf, "%g", y);
    cairo_text_extents_t te;
    cairo_text_extents(cr, buf, &te);
    cairo_move_to(cr, L - 8 - te.x_advance, Y(y) + 5);  // right-aligned against the axis
    cairo_show_text(cr, buf);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, X(x0), Y(y1), X(x1) - X(x0), Y(y0) - Y(y1));
  cairo_stroke(cr);
  cairo_set_font_size(cr, 16);
  cairo_move_to(cr, L, 30);
  cairo_show_text(cr, plot.title.c_str());
  cairo_move_to(cr, (W - L - R) / 2 + L - 80, H - 20);
  cairo_show_text(cr, plot.xlabel.c_str());
  cairo_save(cr);
  {
    cairo_text_extents_t te;
    cairo_text_extents(cr, plot.ylabel.c_str(), &te);
    cairo_move_to(cr, 24, (T + H - B) / 2 + te.x_advance / 2);  // centred along the axis
  }
  cairo_rotate(cr, -std::numbers::pi / 2);
  cairo_show_text(cr, plot.ylabel.c_str());
  cairo_restore(cr);
  cairo_set_font_size(cr, 13);
  double ly = T + 20;
  for (const auto& s : plot.series) {
    cairo_set_source_rgb(cr, s.r, s.g, s.b);
    cairo_set_line_width(cr, s.width);
    const double dash[] = {5.0, 3.0};
    cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
    bool first = true;
    if (s.points) {
      for (size_t k = 0; k < s.x.size(); ++k) {
        if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
        cairo_arc(cr, X(s.x[k]), Y(s.y[k]), 4, 0, 2 * std::numbers::pi);
        cairo_fill(cr);
      }
    }
    for (size_t k = 0; k < s.x.size() && !s.points; ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      if (first)
        cairo_move_to(cr, X(s.x[k]), Y(s.y[k]));
      else
        cairo_line_to(cr, X(s.x[k]), Y(s.y[k]));
      first = false;
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    if (s.label.empty()) continue;  // (drawn, not listed)
    cairo_move_to(cr, W - R - 330, ly);
    cairo_line_to(cr, W - R - 300, ly);
    cairo_stroke(cr);
    cairo_move_to(cr, W - R - 290, ly + 5);
    cairo_show_text(cr, s.label.c_str());
    ly += 20;
  }
  for (const auto& m : plot.markers) {
    cairo_set_source_rgb(cr, m.r, m.g, m.b);
    if (m.vertical) {
      const double dash[] = {6.0, 4.0};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_line_width(cr, 1.5);
      cairo_move_to(cr, X(m.x), Y(y0));
      cairo_line_to(cr, X(m.x), Y(y1));
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      cairo_move_to(cr, X(m.x) + 4, Y(y1) + 15 + 15 * (&m - plot.markers.data()) % 60);
    } else {
      cairo_arc(cr, X(m.x), Y(m.y), 6, 0, 2 * std::numbers::pi);
      cairo_fill(cr);
      cairo_move_to(cr, X(m.x) - 250, Y(m.y) - 10);
    }
    cairo_show_text(cr, m.label.c_str());
  }
  if (bar) {  // the colour scale: a vertical bar right of the plot, its ticks and label
    const ColourBar& cb = plot.colour_bar;
    const double bx = W - R + 20, bw = 22, by0 = Y(y0), by1 = Y(y1);
    const int steps = 100;
    for (int k = 0; k < steps; ++k) {
      double r, g, b;
      colour_of((k + 0.5) / steps, r, g, b);
      cairo_set_source_rgb(cr, r, g, b);
      const double ya = by0 + (by1 - by0) * k / steps, yb = by0 + (by1 - by0) * (k + 1) / steps;
      cairo_rectangle(cr, bx, std::min(ya, yb), bw, std::abs(yb - ya) + 0.5);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, bx, by1, bw, by0 - by1);
    cairo_stroke(cr);
    cairo_set_font_size(cr, 12);
    const int ticks = 5;
    for (int k = 0; k < ticks; ++k) {
      const double u = static_cast<double>(k) / (ticks - 1), v = cb.lo + u * (cb.hi - cb.lo);
      std::snprintf(buf, sizeof buf, "%.2g", cb.log ? std::pow(10.0, v) : v);
      const double yy = by0 + (by1 - by0) * u;
      cairo_move_to(cr, bx + bw, yy);
      cairo_line_to(cr, bx + bw + 5, yy);
      cairo_stroke(cr);
      cairo_move_to(cr, bx + bw + 8, yy + 4);
      cairo_show_text(cr, buf);
    }
    cairo_save(cr);
    cairo_move_to(cr, bx - 6, by0);
    cairo_rotate(cr, -std::numbers::pi / 2);
    cairo_show_text(cr, cb.label.c_str());
    cairo_restore(cr);
  }
  cairo_destroy(cr);
  write_png(surf, path, 6);
}

}  // namespace claydem::io
