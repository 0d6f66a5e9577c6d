#include "claydem/run/build.h"
#include "claydem/run/stage_progress.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <numbers>

#include "claydem/scenario/scenario.h"

namespace claydem::run {

void install_laws(const scenario::Scenario& sc, step::Simulation& s) {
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
      static_cast<contact::LawTerms&>(L) = p.terms;
    }
  }
}

step::Simulation build_simulation(const scenario::Scenario& sc, bool quiet) {
  step::Simulation s;
  install_laws(sc, s);
  for (const auto& d : sc.discs) {
    const size_t k =
        s.particles.add_disc(d.x, d.y, d.r, sc.materials[d.material].density, d.material);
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
  for (const auto& e : sc.erdf) {
    generate::ErdfSpec spec = e.spec;
    const core::Material& mat = sc.materials[e.material];
    // on a terminal one line overwritten in place, on a pipe or a file a line each
    const bool terminal = progress_on_terminal();
    if (!quiet)
      spec.progress = [&](int64_t step, double n, double mu) {
        std::fprintf(stderr, "%s[%s] ERDF %s: step %lld  porosity %.4f (target %.4f)  mu %.3g%s",
                     terminal ? "\r" : "", e.where.c_str(), mat.name.c_str(),
                     static_cast<long long>(step), n, spec.porosity, mu, terminal ? "   " : "\n");
        std::fflush(stderr);
      };
    generate::ErdfResult r;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      r = generate::erdf(spec, mat, s.law(e.material, e.material));
    } catch (const generate::ErdfError& err) {
      throw scenario::InputError(e.where + ".porosity = " + std::to_string(spec.porosity) + ": " +
                                 err.what());
    }
    if (!quiet)
      std::fprintf(stderr,
                   "%s[%s] ERDF %s: %lld particles, porosity %.4f (target %.4f), D %.4g-%.4g m, "
                   "%lld steps, lowest mu %.3g\n",
                   terminal ? "\r" : "", e.where.c_str(), mat.name.c_str(),
                   static_cast<long long>(spec.count), r.porosity, spec.porosity, r.d_min, r.d_max,
                   static_cast<long long>(r.steps), r.lowest_mu);
    double density = mat.density;
    if (e.weight_N_per_m > 0.0) {  // the density that gives the sample its weight
      double area = 0.0;
      for (const auto& d : r.discs) area += std::numbers::pi * d.r * d.r;
      for (const auto& c : r.clusters) area += core::union_of_discs(c).area;
      density = e.weight_N_per_m / (core::norm(sc.gravity) * area);
      s.materials[e.material].density = density;
    }
    for (const auto& d : r.discs)
      s.particles.add_disc(d.centre.x, d.centre.y, d.r, density, e.material);
    for (const auto& c : r.clusters) s.add_cluster(c, density, e.material);
    s.generation_reports.push_back(
        {e.where, mat.name, r.porosity, spec.porosity, r.d_min, r.d_max, r.steps, r.lowest_mu,
         static_cast<int64_t>(r.discs.size() + r.clusters.size()),
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
  }
  s.walls = sc.walls;
  s.settings.gravity = sc.gravity;
  s.settings.reorder_every = sc.reorder_every;
  double rmin = std::numeric_limits<double>::infinity();
  for (double r : s.particles.r) rmin = std::min(rmin, r);
  s.settings.skin = sc.skin > 0.0 ? sc.skin : 0.5 * rmin;
  return s;
}

double scenario_timestep(const scenario::Scenario& sc, const step::Simulation& sim) {
  return sc.timestep > 0.0 ? sc.timestep : sim.estimate_timestep(sc.timestep_safety);
}

}  // namespace claydem::run
