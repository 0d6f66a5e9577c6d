// The plots' layout (io/plot_layout): the legend and every marker's label overlap nothing
// else and stay inside the plot's area, on the cap cover's load figure (three first-crack
// lines within 0.3 cm, the paper's and the field's points, the weight) and where the marks
// coincide.
#include <gtest/gtest.h>

#include <string>

#include "claydem/io/plot_layout.h"

using claydem::io::Box;
using claydem::io::Marker;
using claydem::io::Plot;

namespace {

Plot load_figure(double crack_a, double crack_b, double crack_c, double px, double py) {
  Plot p;
  p.title = "load against displacement";
  claydem::io::Series s{"claydem", {}, {}};
  for (int k = 0; k <= 250; ++k) {
    s.x.push_back(0.1 * k);
    s.y.push_back(14.0 + 30.0 * (1.0 - 1.0 / (1.0 + 0.3 * k * 0.1)) + (k % 7) * 0.5);
  }
  p.series.push_back(s);
  p.series.push_back({"a measured curve", {0, 10, 25}, {14, 35, 41}});
  p.markers.push_back({"field: first crack 2 cm", crack_a, 0, true});
  p.markers.push_back({"paper DEM: first crack 1.7 cm", crack_b, 0, true});
  p.markers.push_back({"claydem: first crack", crack_c, 0, true});
  p.markers.push_back({"field: 42 kN/m2 at 25 cm", px, py, false});
  p.markers.push_back({"paper DEM: ~40 kN/m2 at 19 cm", px, py, false});
  p.markers.push_back({"claydem: 41.2 kN/m2 at 19 cm", px, py, false});
  Marker w{"weight of the layers 13.8 kN/m2", 0, 13.8, false};
  w.horizontal = true;
  p.markers.push_back(w);
  return p;
}

void expect_no_overlap(const Plot& plot) {
  const Plot p = claydem::io::plotted(plot);
  const auto f = claydem::io::frame_of(p, 1000, 650);
  const auto lay = claydem::io::layout_labels(p, f);
  ASSERT_EQ(lay.labels.size(), p.markers.size());
  ASSERT_FALSE(lay.legend.empty());
  std::vector<Box> all = {lay.legend};
  for (const Box& b : lay.labels) {
    ASSERT_FALSE(b.empty());
    all.push_back(b);
  }
  for (size_t a = 0; a < all.size(); ++a) {
    EXPECT_GE(all[a].x0, lay.area.x0) << a;
    EXPECT_LE(all[a].x1, lay.area.x1) << a;
    EXPECT_GE(all[a].y0, lay.area.y0) << a;
    EXPECT_LE(all[a].y1, lay.area.y1) << a;
    for (size_t b = a + 1; b < all.size(); ++b)
      EXPECT_FALSE(all[a].overlaps(all[b])) << "boxes " << a << " and " << b;
  }
}

}  // namespace

TEST(PlotLayout, TheLoadFigureLabelsOverlapNothing) {
  expect_no_overlap(load_figure(2.0, 1.7, 1.81, 19.0, 40.0));
}

TEST(PlotLayout, CoincidingMarksStillGetSeparateLabels) {
  expect_no_overlap(load_figure(2.0, 2.0, 2.0, 19.0, 40.0));
}

// The legend goes to the corner with no marker line and the fewest data points: a line
// near the right edge sends it left.
TEST(PlotLayout, TheLegendAvoidsMarkerLines) {
  Plot p;
  p.series.push_back({"rising", {0, 10}, {0, 10}});
  p.markers.push_back({"a limit", 9.5, 0, true});
  const Plot q = claydem::io::plotted(p);
  const auto f = claydem::io::frame_of(q, 1000, 650);
  const auto lay = claydem::io::layout_labels(q, f);
  EXPECT_LT(lay.legend.x1, f.X(9.5));
  // the rising line fills the top right and the bottom left: the top left is free
  EXPECT_LT(lay.legend.y1, 0.5 * (lay.area.y0 + lay.area.y1));
}
