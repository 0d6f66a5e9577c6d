#include "claydem/io/plot_layout.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

namespace claydem::io {

namespace {
double nice_step(double range) {
  const double raw = range / 6.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}
constexpr double kLabelFont = 13, kLabelH = 18, kLegendRow = 20;
}  // namespace

Plot plotted(const Plot& plot) {
  Plot p = plot;
  if (!plot.log_y) return p;
  auto lg = [](double y) { return y > 0.0 ? std::log10(y) : std::nan(""); };
  for (auto& s : p.series)
    for (double& y : s.y) y = lg(y);
  for (auto& m : p.markers)
    if (!m.vertical) m.y = lg(m.y);
  return p;
}

Frame frame_of(const Plot& plot, int W, int H) {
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
    if (!m.horizontal) {
      x0 = std::min(x0, m.x);
      x1 = std::max(x1, m.x);
    }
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
  Frame f;
  if (plot.equal_aspect) {  // widen the range of the axis with the larger scale
    const double sx = (x1 - x0) / (W - L - R), sy = (y1 - y0) / (H - T - B);
    if (sx > sy)
      y1 = y0 + sx * (H - T - B);
    else
      x1 = x0 + sy * (W - L - R);
  }
  f.x0 = x0;
  f.x1 = x1;
  f.y0 = y0;
  f.y1 = y1;
  f.xs = xs;
  f.ys = ys;
  f.fine_log = fine_log;
  f.L = L;
  f.R = R;
  f.T = T;
  f.B = B;
  f.W = W;
  f.H = H;
  return f;
}

namespace {

// The data as points every few pixels along each line (pixels).
std::vector<std::pair<double, double>> data_points(const Plot& p, const Frame& f) {
  std::vector<std::pair<double, double>> pts;
  for (const auto& s : p.series)
    for (size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      const double X = f.X(s.x[k]), Y = f.Y(s.y[k]);
      pts.push_back({X, Y});
      if (k + 1 < s.x.size() && !s.points && std::isfinite(s.x[k + 1]) &&
          std::isfinite(s.y[k + 1])) {
        const double X1 = f.X(s.x[k + 1]), Y1 = f.Y(s.y[k + 1]);
        const int n = static_cast<int>(std::min(400.0, std::hypot(X1 - X, Y1 - Y) / 4.0));
        for (int j = 1; j < n; ++j) pts.push_back({X + (X1 - X) * j / n, Y + (Y1 - Y) * j / n});
      }
    }
  return pts;
}

// A place a label of w x h pixels may take, and how far it is from its mark.
struct Candidate {
  Box b;
  double distance;
};

// The places of marker m's label, nearest first: beside a vertical line at any height,
// above or under a horizontal one anywhere along it, around a point on rings further out.
std::vector<Candidate> candidates(const Marker& m, const Frame& f, const Box& area, double w,
                                  double h) {
  std::vector<Candidate> c;
  if (m.vertical) {
    const double X = f.X(m.x);
    for (double y = area.y0 + 4; y + h <= area.y1 - 4; y += 0.5 * h)
      for (const double side : {1.0, -1.0}) {
        const Box b = side > 0 ? Box{X + 4, y, X + 4 + w, y + h} : Box{X - 4 - w, y, X - 4, y + h};
        c.push_back({b, y - area.y0});
      }
  } else if (m.horizontal) {
    const double Y = f.Y(m.y);
    for (double x = area.x1 - 4 - w; x >= area.x0 + 4; x -= 0.25 * w)
      for (const double side : {-1.0, 1.0}) {
        const Box b = side < 0 ? Box{x, Y - 3 - h, x + w, Y - 3} : Box{x, Y + 3, x + w, Y + 3 + h};
        c.push_back({b, area.x1 - x});
      }
  } else {
    const double X = f.X(m.x), Y = f.Y(m.y);
    for (const double r : {8.0, 30.0, 60.0, 100.0, 160.0})
      for (int a = 0; a < 16; ++a) {
        const double t = a * std::numbers::pi / 8.0, dx = r * std::cos(t), dy = -r * std::sin(t);
        // the box's corner or edge nearest the point at distance r in direction t
        const double bx = dx >= 0 ? X + dx : X + dx - w, by = dy >= 0 ? Y + dy : Y + dy - h;
        c.push_back({{bx, by, bx + w, by + h}, r});
      }
  }
  return c;
}

}  // namespace

LabelLayout layout_labels(const Plot& p, const Frame& f) {
  LabelLayout out;
  out.area = {f.L, f.T, f.W - f.R, f.H - f.B};
  // text widths in the drawing's font
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 4, 4);
  const std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> owner(
      surf, cairo_surface_destroy);
  cairo_t* cr = cairo_create(surf);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, kLabelFont);
  auto width_of = [&](const std::string& s) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.c_str(), &e);
    return e.x_advance;
  };
  const std::vector<std::pair<double, double>> pts = data_points(p, f);
  auto covered = [&](const Box& b) {
    int n = 0;
    for (const auto& [x, y] : pts) n += x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1;
    return n;
  };
  // marker lines across a box (vertical and horizontal ones), other than `self`
  auto lines_across = [&](const Box& b, size_t self) {
    int n = 0;
    for (size_t k = 0; k < p.markers.size(); ++k) {
      if (k == self) continue;
      const Marker& m = p.markers[k];
      if (m.vertical && f.X(m.x) >= b.x0 && f.X(m.x) <= b.x1) ++n;
      if (m.horizontal && f.Y(m.y) >= b.y0 && f.Y(m.y) <= b.y1) ++n;
    }
    return n;
  };
  auto inside = [&](const Box& b) {
    return b.x0 >= out.area.x0 + 2 && b.x1 <= out.area.x1 - 2 && b.y0 >= out.area.y0 + 2 &&
           b.y1 <= out.area.y1 - 2;
  };
  // the legend: the corner with the fewest data points and marker lines under it
  double lw = 0;
  int rows = 0;
  for (const auto& s : p.series)
    if (!s.label.empty()) {
      lw = std::max(lw, width_of(s.label));
      ++rows;
    }
  if (rows > 0) {
    const double w = 50 + lw + 10, h = rows * kLegendRow + 8, m = 8;
    const Box corners[] = {
        {out.area.x1 - m - w, out.area.y0 + m, out.area.x1 - m, out.area.y0 + m + h},
        {out.area.x0 + m, out.area.y0 + m, out.area.x0 + m + w, out.area.y0 + m + h},
        {out.area.x1 - m - w, out.area.y1 - m - h, out.area.x1 - m, out.area.y1 - m},
        {out.area.x0 + m, out.area.y1 - m - h, out.area.x0 + m + w, out.area.y1 - m}};
    double best = std::numeric_limits<double>::infinity();
    for (const Box& b : corners) {
      const double cost = covered(b) + 1000.0 * lines_across(b, p.markers.size());
      if (cost < best) {
        best = cost;
        out.legend = b;
      }
    }
  }
  // the labels, in marker order: candidates nearest first, the first that overlaps
  // nothing placed and stays inside, the fewest data points under it
  out.labels.assign(p.markers.size(), Box{});
  out.leader.assign(p.markers.size(), false);
  std::vector<Box> placed;
  if (!out.legend.empty()) placed.push_back(out.legend);
  for (size_t k = 0; k < p.markers.size(); ++k) {
    const Marker& m = p.markers[k];
    if (m.label.empty()) continue;
    const double w = width_of(m.label) + 8, h = kLabelH;
    const std::vector<Candidate> c = candidates(m, f, out.area, w, h);
    const Candidate* best = nullptr;
    double best_cost = std::numeric_limits<double>::infinity();
    const Candidate* fallback = nullptr;
    double fallback_overlap = std::numeric_limits<double>::infinity();
    for (const Candidate& cd : c) {
      if (!inside(cd.b)) continue;
      int hits = 0;
      for (const Box& q : placed) hits += cd.b.overlaps(q);
      const double cost = covered(cd.b) + 200.0 * lines_across(cd.b, k) + 0.05 * cd.distance;
      if (hits == 0 && cost < best_cost) {
        best_cost = cost;
        best = &cd;
      }
      if (hits > 0 && hits + 1e-3 * cost < fallback_overlap) {
        fallback_overlap = hits + 1e-3 * cost;
        fallback = &cd;
      }
    }
    const Candidate* chosen = best ? best : fallback;
    if (!chosen) continue;
    out.labels[k] = chosen->b;
    out.leader[k] = !m.vertical && !m.horizontal && chosen->distance > 20.0;
    placed.push_back(chosen->b);
  }
  cairo_destroy(cr);
  return out;
}

}  // namespace claydem::io
