// Timestep estimate.
//
// Each free body is treated as a mass on the stiffest spring it can meet:
//   translation  dt_t = sqrt(m / K),         K = largest contact normal (or shear) stiffness
//                                             of the body's material with any material in use
//   rotation     dt_r = sqrt(I / (Ks l^2)),  l = largest lever arm (disc radius; for a
//                                             cluster, member offset + radius)
// For a cluster of n discs the mass and inertia are shared among its n members
// (m/n, I/n), since each member can carry its own contacts.
// A law's terms add their rotational springs to the rotation's (contact/extended_law.h's
// rotational_stiffness, each term's bound per r^2 for the disc's own radius r):
// dt_r = sqrt(I / (Ks l^2 + Kr)), Kr = rotational_stiffness r^2.
// The critical timestep of one such oscillator under leapfrog is 2 sqrt(m/K); a disc in a
// dense packing meets ~4-6 contacts at once, so the returned value, safety * min(dt),
// with safety 0.2 by default (the peers' benchmark choice, 0.2 sqrt(m_min/kn)), leaves a
// margin of ~5x on the critical step for coordination up to 6.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "claydem/step/simulation.h"

#include "claydem/contact/extended_law.h"

namespace claydem::step {

double Simulation::estimate_timestep(double safety) const {
  const auto& p = particles;
  const size_t nm = materials.size();
  std::vector<char> used(nm, 0);
  for (int32_t m : p.material) used[m] = 1;
  for (const auto& w : walls) used[w.material] = 1;
  std::vector<double> kmax(nm, 0.0), ksmax(nm, 0.0), krot(nm, 0.0);  // krot: per r^2
  for (size_t a = 0; a < nm; ++a)
    for (size_t b = 0; b < nm; ++b)
      if (used[b]) {
        const contact::PairLaw& L = laws[a * nm + b];
        kmax[a] = std::max(kmax[a], L.kn);
        ksmax[a] = std::max(ksmax[a], L.ks);
        krot[a] = std::max(krot[a], contact::rotational_stiffness(L));
      }
  double dt = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < p.size(); ++i) {
    const int32_t m = p.material[i];
    double mass, inertia, lever = p.r[i];
    if (p.body[i] < 0) {
      mass = 1.0 / p.inv_mass[i];
      inertia = 1.0 / p.inv_inertia[i];
    } else {
      const int32_t b = p.body[i];
      const double n = clusters.count[b];
      mass = clusters.mass[b] / n;
      inertia = clusters.inertia[b] / n;
      lever += std::hypot(p.x[i] - clusters.x[b], p.y[i] - clusters.y[b]);
    }
    const double k = std::max(kmax[m], ksmax[m]);
    if (k > 0.0) dt = std::min(dt, std::sqrt(mass / k));
    if (krot[m] > 0.0)
      dt =
          std::min(dt, std::sqrt(inertia / (ksmax[m] * lever * lever + krot[m] * p.r[i] * p.r[i])));
    else if (ksmax[m] > 0.0)
      dt = std::min(dt, std::sqrt(inertia / (ksmax[m] * lever * lever)));
  }
  return safety * dt;
}

}  // namespace claydem::step
