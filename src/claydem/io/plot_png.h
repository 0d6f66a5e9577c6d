// claydem::io plot -- simple x-y line plots as PNG (Cairo): axes with ticks and labels
// in units, several series, reference markers (points and vertical lines) with labels.
#pragma once
#include <string>
#include <vector>

namespace claydem::io {

struct Series {
  std::string label;  // "" : drawn but left out of the legend
  std::vector<double> x, y;
  double r = 0.1, g = 0.3, b = 0.8;
  bool points = false;  // markers at the data points instead of a line
};

struct Marker {  // a labelled point, or a vertical line when `vertical`
  std::string label;
  double x = 0.0, y = 0.0;
  bool vertical = false;
  double r = 0.8, g = 0.1, b = 0.1;
};

struct Plot {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  std::vector<Marker> markers;
  bool equal_aspect = false;  // the same scale on both axes (circles stay circles)
  bool log_y = false;         // a logarithmic y axis (decades; values <= 0 are left out)
};

void plot_png(const Plot& plot, const std::string& path, int width = 1000, int height = 650);

}  // namespace claydem::io
