#include "claydem/study/run_cost.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "claydem/generate/erdf.h"

namespace claydem::study {

double estimated_work(const scenario::Scenario& sc) {
  const scenario::CoverSpec& c = sc.cover;
  if (!c.enabled || c.layers.empty() || !(c.speed > 0.0)) return 1.0;
  double discs = 0.0, dmin = std::numeric_limits<double>::infinity();
  for (const auto& l : c.layers) {
    if (l.count < 1) return 1.0;
    generate::ErdfSpec g = l.generation;
    g.porosity = l.porosity;
    const double solid = (1.0 - l.porosity) * c.width * l.thickness;
    // the layer's mean diameter, given or as its count gives it (scenario::build_cover)
    const double d = l.mean_diameter > 0.0 ? l.mean_diameter
                                           : std::sqrt(solid / static_cast<double>(l.count) /
                                                       generate::mean_particle_area(g, 1.0));
    discs += static_cast<double>(l.count) * (g.clusters ? 2.0 : 1.0);
    if (d > 0.0) dmin = std::min(dmin, d);
  }
  if (!std::isfinite(dmin)) return 1.0;
  return discs * (c.movement_end / c.speed + c.ramp) / dmin;
}

double time_left(const std::vector<RunClock>& runs, double pace) {
  double left = 0.0;
  int going = 0;
  for (const RunClock& r : runs) {
    const double t = r.work * pace;
    if (r.elapsed_s < 0.0) {
      left += t;
    } else {
      left += std::max(0.0, t - r.elapsed_s);
      ++going;
    }
  }
  return left / std::max(1, going);
}

}  // namespace claydem::study
