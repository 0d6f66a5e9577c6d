#include "claydem/lab/build.h"

#include <algorithm>
#include <limits>

namespace claydem::lab {

step::Simulation build_simulation(const io::Scenario& sc) {
  step::Simulation s;
  s.materials = sc.materials;
  s.default_laws();
  for (const auto& p : sc.pairs) {
    for (const auto& [a, b] : {std::pair{p.a, p.b}, std::pair{p.b, p.a}}) {
      contact::PairLaw& L = s.law(a, b);
      if (p.contact_stiffness) {
        L.kn = p.kn;
        L.ks = p.ks;
      }
      if (p.mu) L.mu = *p.mu;
      L.rule = p.rule;
      L.an = p.an;
      L.as = p.as;
      L.beta = p.damping_ratio;
    }
  }
  for (const auto& d : sc.discs) {
    const size_t k = s.particles.add_disc(d.x, d.y, d.r, sc.materials[d.material].density,
                                          d.material);
    s.particles.vx[k] = d.vx;
    s.particles.vy[k] = d.vy;
    s.particles.omega[k] = d.omega;
  }
  for (const auto& c : sc.clusters) {
    std::vector<core::DiscShape> shape;
    for (size_t k = 0; k < c.r.size(); ++k) shape.push_back({{c.x[k], c.y[k]}, c.r[k]});
    const int32_t b = s.add_cluster(shape, sc.materials[c.material].density, c.material);
    s.clusters.vx[b] = c.vx;
    s.clusters.vy[b] = c.vy;
    s.clusters.omega[b] = c.omega;
  }
  s.walls = sc.walls;
  s.settings.gravity = sc.gravity;
  s.settings.reorder_every = sc.reorder_every;
  double rmin = std::numeric_limits<double>::infinity();
  for (double r : s.particles.r) rmin = std::min(rmin, r);
  s.settings.skin = sc.skin > 0.0 ? sc.skin : 0.5 * rmin;
  return s;
}

double scenario_timestep(const io::Scenario& sc, const step::Simulation& sim) {
  return sc.timestep > 0.0 ? sc.timestep : sim.estimate_timestep(sc.timestep_safety);
}

}  // namespace claydem::lab
