#include "claydem/io/plot_png.h"
#include "claydem/io/cairo_canvas.h"
#include "claydem/io/plot_layout.h"
#include "claydem/io/png_write.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>

namespace claydem::io {

void colour_of(double u, double& r, double& g, double& b) {
  u = std::clamp(u, 0.0, 1.0);
  r = u;
  g = 0.15 + 0.6 * u * (1.0 - u);
  b = 1.0 - u;
}

namespace {

// The grid, the ticks and their values, the frame, the title and the axes' labels.
void draw_axes(cairo_t* cr, const Plot& plot, const Frame& f) {
  [[maybe_unused]] const double x0 = f.x0, x1 = f.x1, y0 = f.y0, y1 = f.y1, xs = f.xs, ys = f.ys;
  [[maybe_unused]] const double L = f.L, R = f.R, T = f.T, B = f.B;
  [[maybe_unused]] const int W = f.W, H = f.H;
  [[maybe_unused]] auto X = [&](double x) { return f.X(x); };
  [[maybe_unused]] auto Y = [&](double y) { return f.Y(y); };
  const bool fine_log = f.fine_log;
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
    std::snprintf(buf, sizeof buf, "%g", std::abs(x) < 1e-9 * xs ? 0.0 : x);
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
      std::snprintf(buf, sizeof buf, "%g", std::abs(y) < 1e-9 * ys ? 0.0 : y);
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
}

// Each series as a line (dashed or not) or as points.
void draw_series(cairo_t* cr, const Plot& plot, const Frame& f) {
  auto X = [&](double x) { return f.X(x); };
  auto Y = [&](double y) { return f.Y(y); };
  cairo_set_font_size(cr, 13);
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
  }
}

// The markers, then the legend and the labels where the layout put them, over everything.
void draw_marks(cairo_t* cr, const Plot& plot, const Frame& f, const LabelLayout& lay) {
  [[maybe_unused]] const double x0 = f.x0, x1 = f.x1, y0 = f.y0, y1 = f.y1, xs = f.xs, ys = f.ys;
  [[maybe_unused]] const double L = f.L, R = f.R, T = f.T, B = f.B;
  [[maybe_unused]] const int W = f.W, H = f.H;
  [[maybe_unused]] auto X = [&](double x) { return f.X(x); };
  [[maybe_unused]] auto Y = [&](double y) { return f.Y(y); };
  // the marks, then the legend and the labels over everything, each on a white box
  for (const auto& m : plot.markers) {
    cairo_set_source_rgb(cr, m.r, m.g, m.b);
    if (m.vertical || m.horizontal) {
      const double dash[] = {6.0, 4.0};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_line_width(cr, 1.5);
      if (m.vertical) {
        cairo_move_to(cr, X(m.x), Y(y0));
        cairo_line_to(cr, X(m.x), Y(y1));
      } else {
        cairo_move_to(cr, X(x0), Y(m.y));
        cairo_line_to(cr, X(x1), Y(m.y));
      }
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    } else {
      cairo_arc(cr, X(m.x), Y(m.y), 6, 0, 2 * std::numbers::pi);
      cairo_fill(cr);
    }
  }
  auto white_box = [&](const Box& b) {
    cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
    cairo_rectangle(cr, b.x0, b.y0, b.x1 - b.x0, b.y1 - b.y0);
    cairo_fill(cr);
  };
  if (!lay.legend.empty()) {
    white_box(lay.legend);
    cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, lay.legend.x0, lay.legend.y0, lay.legend.x1 - lay.legend.x0,
                    lay.legend.y1 - lay.legend.y0);
    cairo_stroke(cr);
    double ly = lay.legend.y0 + 14;
    for (const auto& s : plot.series) {
      if (s.label.empty()) continue;
      cairo_set_source_rgb(cr, s.r, s.g, s.b);
      cairo_set_line_width(cr, std::min(s.width, 4.0));
      const double dash[] = {5.0, 3.0};
      cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
      if (s.points) {
        cairo_arc(cr, lay.legend.x0 + 25, ly, 4, 0, 2 * std::numbers::pi);
        cairo_fill(cr);
      } else {
        cairo_move_to(cr, lay.legend.x0 + 10, ly);
        cairo_line_to(cr, lay.legend.x0 + 40, ly);
        cairo_stroke(cr);
      }
      cairo_set_dash(cr, nullptr, 0, 0);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      cairo_move_to(cr, lay.legend.x0 + 50, ly + 5);
      cairo_show_text(cr, s.label.c_str());
      ly += 20;
    }
  }
  for (size_t k = 0; k < plot.markers.size(); ++k) {
    const Marker& m = plot.markers[k];
    const Box& b = lay.labels[k];
    if (m.label.empty() || b.empty()) continue;
    if (lay.leader[k]) {  // from the box's nearest point to the mark
      const double px = std::clamp(X(m.x), b.x0, b.x1), py = std::clamp(Y(m.y), b.y0, b.y1);
      cairo_set_source_rgb(cr, m.r, m.g, m.b);
      cairo_set_line_width(cr, 1.0);
      cairo_move_to(cr, px, py);
      cairo_line_to(cr, X(m.x), Y(m.y));
      cairo_stroke(cr);
    }
    white_box(b);
    cairo_set_source_rgb(cr, m.r, m.g, m.b);
    cairo_move_to(cr, b.x0 + 4, b.y1 - 5);
    cairo_show_text(cr, m.label.c_str());
  }
}

// The colour scale: a vertical bar right of the plot, its ticks and label.
void draw_colour_bar(cairo_t* cr, const Plot& plot, const Frame& f) {
  [[maybe_unused]] const double x0 = f.x0, x1 = f.x1, y0 = f.y0, y1 = f.y1, xs = f.xs, ys = f.ys;
  [[maybe_unused]] const double L = f.L, R = f.R, T = f.T, B = f.B;
  [[maybe_unused]] const int W = f.W, H = f.H;
  [[maybe_unused]] auto X = [&](double x) { return f.X(x); };
  [[maybe_unused]] auto Y = [&](double y) { return f.Y(y); };
  char buf[64];
  {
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
}

}  // namespace

void plot_png(const Plot& plot_in, const std::string& path, int W, int H) {
  // a log axis: the same plot of log10 y, its ticks at whole decades
  const Plot plot = plotted(plot_in);
  const Frame f = frame_of(plot, W, H);
  const LabelLayout lay = layout_labels(plot, f);
  Canvas canvas(W, H);
  cairo_t* cr = canvas.cr();
  draw_axes(cr, plot, f);
  draw_series(cr, plot, f);
  draw_marks(cr, plot, f, lay);
  if (!plot.colour_bar.label.empty()) draw_colour_bar(cr, plot, f);
  canvas.write(path, 6);
}

}  // namespace claydem::io
