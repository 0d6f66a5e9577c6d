// claydem::io plot layout -- where a plot's axes, legend and labels go (io/plot_png draws
// them). The axes' ranges from the data; the legend in the corner of the plot's area that
// covers the fewest data points and no marker line; each marker's label in the place
// nearest its mark that overlaps no other label, the legend or a marker line and covers
// the fewest data points, inside the plot's area.
#pragma once
#include <vector>

#include "claydem/io/plot_png.h"

namespace claydem::io {

// The plot's axes: data ranges and tick steps, margins (pixels) and the pixel mapping.
struct Frame {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1, xs = 1, ys = 1;
  bool fine_log = false;  // a log axis over less than two decades: 1-2-5 ticks
  double L = 0, R = 0, T = 0, B = 0;
  int W = 0, H = 0;
  double X(double x) const { return L + (x - x0) / (x1 - x0) * (W - L - R); }
  double Y(double y) const { return H - B - (y - y0) / (y1 - y0) * (H - T - B); }
};

// `plot` with log10 of its y values when plot.log_y (the plot drawn), else a copy.
Plot plotted(const Plot& plot);
// The axes of `p`, a plot as plotted() returns it, on a W x H picture.
Frame frame_of(const Plot& p, int W, int H);

struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels, y down
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  bool empty() const { return !(x1 > x0); }
};

struct LabelLayout {
  Box area;                 // the plot's area (inside the axes)
  Box legend;               // empty when no series has a label
  std::vector<Box> labels;  // per marker (empty for an empty label)
  // a label moved away from its mark: a leader line from the box to the mark
  std::vector<bool> leader;
};

// Where the legend and the markers' labels of `p` (as plotted() returns it) go.
LabelLayout layout_labels(const Plot& p, const Frame& f);

}  // namespace claydem::io
