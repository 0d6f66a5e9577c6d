// claydem::lab::lab_test side bands -- the lateral strain of a sample without lateral
// walls (unconfined compression, direct tension): the stable ids of the particles whose
// centres lie within a band of the sample's left and right edges, and the change of the
// distance between the two bands' mean x.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "claydem/core/particles.h"
#include "claydem/step/simulation.h"

namespace claydem::lab::lab_test {

// Side bands for the lateral strain without lateral walls: stable ids of the particles
// whose centres lie within one largest diameter of the sample's left / right edge.
struct SideBands {
  std::vector<int8_t> side;  // by id: -1 left, +1 right, 0 neither
  double w0 = 0.0;           // mean x right - mean x left at the start
  static std::pair<double, double> means(const step::Simulation& s,
                                         const std::vector<int8_t>& side) {
    const auto& p = s.particles;
    double sl = 0.0, sr = 0.0;
    int nl = 0, nr = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      const int8_t k = side[p.id[i]];
      if (k < 0) {
        sl += p.x[i];
        ++nl;
      } else if (k > 0) {
        sr += p.x[i];
        ++nr;
      }
    }
    return {nl ? sl / nl : 0.0, nr ? sr / nr : 0.0};
  }
  SideBands(const step::Simulation& s, double band) : side(s.particles.size(), 0) {
    const auto& p = s.particles;
    const core::Box box = core::bounding_box(p);
    const double x0 = box.x0, x1 = box.x1;
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.x[i] < x0 + band) side[p.id[i]] = -1;
      if (p.x[i] > x1 - band) side[p.id[i]] = 1;
    }
    const auto [l, r] = means(s, side);
    w0 = r - l;
  }
  // Width change / reference width, positive when the sample narrows.
  double strain(const step::Simulation& s, double width) const {
    const auto [l, r] = means(s, side);
    return -((r - l) - w0) / width;
  }
};

inline double sample_width(const step::Simulation& s) {
  const core::Box box = core::bounding_box(s.particles);
  return box.x1 - box.x0;
}

}  // namespace claydem::lab::lab_test
