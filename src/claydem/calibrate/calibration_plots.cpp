#include "claydem/calibrate/calibration_plots.h"

#include <algorithm>
#include <cmath>

#include "claydem/io/number_text.h"
#include "claydem/io/plot_png.h"

namespace claydem::calibrate {

void draw_convergence(const Result& res, const std::string& title, const std::string& path) {
  io::Plot p{title, "evaluation", "log10 misfit J", {}, {}};
  io::Series s{"J", {}, {}};
  io::Series b{"best so far", {}, {}};
  b.r = 0.85;
  b.g = 0.35;
  b.b = 0.1;
  double so_far = HUGE_VAL;
  for (const auto& e : res.evaluations) {
    so_far = std::min(so_far, e.objective);
    if (!std::isfinite(e.objective)) continue;  // a failed evaluation: no point
    s.x.push_back(e.index);
    s.y.push_back(std::log10(std::max(e.objective, 1e-12)));
    b.x.push_back(e.index);
    b.y.push_back(std::log10(std::max(so_far, 1e-12)));
  }
  s.points = true;
  p.series = {s, b};
  io::plot_png(p, path);
}

void draw_sensitivity(const Result& res, const std::vector<FreeParameter>& free, const Target& t,
                      const std::vector<double>& best, const std::string& title,
                      const std::string& path) {
  static constexpr double kPalette[][3] = {
      {0.1, 0.3, 0.8}, {0.85, 0.35, 0.1}, {0.1, 0.6, 0.2}, {0.6, 0.1, 0.6}, {0.2, 0.2, 0.2}};
  io::Plot q{title, "parameter / best value", t.name, {}, {}};
  for (size_t k = 0; k < free.size(); ++k) {
    io::Series sk{free[k].name, {}, {}};
    for (const auto& e : res.evaluations) {
      if (!std::isfinite(e.figures.at(t.name))) continue;  // a failed evaluation
      sk.x.push_back(e.params[k] / best[k]);
      sk.y.push_back(e.figures.at(t.name));
    }
    sk.points = true;
    sk.r = kPalette[k % 5][0];
    sk.g = kPalette[k % 5][1];
    sk.b = kPalette[k % 5][2];
    q.series.push_back(sk);
  }
  q.markers.push_back({"target " + io::human(t.value), 1.0, t.value, false});
  io::plot_png(q, path);
}

}  // namespace claydem::calibrate
