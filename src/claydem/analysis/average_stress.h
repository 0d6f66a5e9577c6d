// claydem::analysis average stress -- the Love-Weber mean stress of the particles whose
// centres (cluster: body centroid) lie in a window:
//   sigma = -(1 - n) / (sum of their areas) * sum_p sum_(contacts c of p) (x_c - X_p) (x) f_c
// with f_c the force on p at contact point x_c (particle and wall contacts), X_p the
// body's centroid and n the window's porosity (areas clipped to the window) -- PFC2D's
// measurement-circle formula on a rectangle. Compression positive; Pa (N/m per m).
// In static equilibrium it equals the boundary traction average; away from the walls it
// is an independent check of the stress computed from the wall forces.
#pragma once
#include <vector>

#include "claydem/core/vec2.h"
#include "claydem/step/simulation.h"

namespace claydem::analysis {

struct Stress2 {
  double xx = 0.0, yy = 0.0, xy = 0.0;  // Pa, compression positive
  int particles = 0;
};

Stress2 window_stress(const step::Simulation& sim, core::Vec2 lo, core::Vec2 hi);

// The Love-Weber stress of each particle (index order) from its pair contacts alone:
// -(1 / (pi r^2)) sum_c l_c n_c (x) f_c, n_c towards the other disc, l_c the arm to the
// middle of the overlap (particles = 1).
std::vector<Stress2> particle_stresses(const step::Simulation& sim);

}  // namespace claydem::analysis
