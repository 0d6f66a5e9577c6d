// claydem::io plot -- simple x-y line plots as PNG (Cairo): axes with ticks and labels
// in units, several series, reference markers (points, vertical and horizontal lines) with
// labels; the legend and the labels placed where they overlap nothing (io/plot_layout).
#pragma once
#include <string>
#include <vector>

namespace claydem::io {

struct Series {
  std::string label;  // "" : drawn but left out of the legend
  std::vector<double> x, y;
  double r = 0.1, g = 0.3, b = 0.8;
  bool points = false;  // markers at the data points instead of a line
  double width = 2.0;   // line width, pixels
  bool dashed = false;
};

struct Marker {  // a labelled point, a vertical line at x, or a horizontal line at y
  std::string label;
  double x = 0.0, y = 0.0;
  bool vertical = false;
  double r = 0.8, g = 0.1, b = 0.1;
  bool horizontal = false;
};

// A colour scale drawn as a bar at the right of the plot: colour_of(u), u in [0, 1], from
// lo (blue) to hi (red), ticks in the values (log10 of them when `log`).
struct ColourBar {
  std::string label;  // "" : no bar
  double lo = 0.0, hi = 1.0;
  bool log = false;
};
// The blue-to-red scale of ColourBar, u in [0, 1].
void colour_of(double u, double& r, double& g, double& b);

struct Plot {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  std::vector<Marker> markers;
  bool equal_aspect = false;  // the same scale on both axes (circles stay circles)
  // a logarithmic y axis (values <= 0 are left out): ticks at whole decades, or at 1, 2 and
  // 5 times them where the data span less than two decades
  bool log_y = false;
  ColourBar colour_bar{};
  // the y axis' range when y_lo < y_hi (else from the data)
  double y_lo = 0.0, y_hi = 0.0;
};

void plot_png(const Plot& plot, const std::string& path, int width = 1000, int height = 650);

}  // namespace claydem::io
