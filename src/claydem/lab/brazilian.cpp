// The Brazilian test: a disc carved from the square sample, compressed between two flat platens.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "claydem/analysis/average_stress.h"
#include "claydem/analysis/curves.h"
#include "claydem/io/number_text.h"
#include "claydem/lab/lab_test.h"
#include "claydem/lab/side_bands.h"

namespace claydem::lab::lab_test {

json brazilian(Lab& lab, const step::Simulation& base, double, std::vector<BiaxialResult>&) {
  const std::string f = lab.folder("brazilian");
  step::Simulation sim;
  const Vec2 c = 0.5 * (lab.lo + lab.hi);
  const double R = 0.5 * (lab.hi.x - lab.lo.x);
  const auto& bp = base.particles;
  std::vector<int32_t> by_id(bp.size());
  for (size_t i = 0; i < bp.size(); ++i) by_id[bp.id[i]] = static_cast<int32_t>(i);
  std::vector<int32_t> kept;  // base indices, in id order
  for (int32_t i : by_id)
    if (std::hypot(bp.x[i] - c.x, bp.y[i] - c.y) + bp.r[i] <= R) kept.push_back(i);
  auto make = [&](const std::vector<int32_t>& idx) {
    sim = step::Simulation{};
    sim.materials = base.materials;
    sim.laws = base.laws;
    sim.settings = base.settings;
    for (int32_t i : idx) sim.particles.add_disc(bp.x[i], bp.y[i], bp.r[i], lab.rho, lab.mat);
    sim.rebuild();
    return lab.bonded(sim) ? sim.install_bonds(lab.mat, lab.mat, 0.0) : 0;
  };
  int64_t bonds = make(kept);
  size_t loose = 0;
  if (lab.bonded(sim)) {
    // The carved disc is the largest bonded body: particles held by no bond to it (rim
    // particles cut from their neighbours, rattlers) would fall away from a real
    // specimen; they are left out.
    const auto& p = sim.particles;
    std::vector<int32_t> root(p.size());
    for (size_t i = 0; i < p.size(); ++i) root[i] = static_cast<int32_t>(i);
    auto find = [&](int32_t a) {
      while (root[a] != a) a = root[a] = root[root[a]];
      return a;
    };
    const auto& cc = sim.contacts;
    for (size_t k = 0; k < cc.size(); ++k)
      if (cc.flags[k] & contact::kBonded) root[find(cc.i[k])] = find(cc.j[k]);
    std::vector<int32_t> size(p.size(), 0);
    for (size_t i = 0; i < p.size(); ++i) ++size[find(static_cast<int32_t>(i))];
    const int32_t big =
        static_cast<int32_t>(std::max_element(size.begin(), size.end()) - size.begin());
    std::vector<int32_t> body;  // in id order (the new store is in id order)
    std::vector<int32_t> new_by_id(p.size());
    for (size_t i = 0; i < p.size(); ++i) new_by_id[p.id[i]] = static_cast<int32_t>(i);
    for (size_t k = 0; k < kept.size(); ++k)
      if (find(new_by_id[k]) == big) body.push_back(kept[k]);
    loose = kept.size() - body.size();
    if (loose > 0) bonds = make(body);
  }
  const run::StopReason r0 = lab.run_stage(
      sim, f + ": relax", lab.L.max_prepare_steps, [](step::Simulation&) {},
      lab.settled([](const step::Simulation&) { return true; }));
  if (r0 == run::StopKind::kMaxSteps)
    lab.warn(f + ": the relaxation did not settle (max_prepare_steps)");
  const auto& p = sim.particles;
  double ymin = 1e300, ymax = -1e300;
  for (size_t i = 0; i < p.size(); ++i) {
    ymin = std::min(ymin, p.y[i] - p.r[i]);
    ymax = std::max(ymax, p.y[i] + p.r[i]);
  }
  sim.walls = {core::line_wall("platen_bottom", {c.x, ymin}, {0.0, 1.0}, lab.L.platen),
               core::line_wall("platen_top", {c.x, ymax}, {0.0, -1.0}, lab.L.platen)};
  sim.rebuild();
  auto& W = sim.walls;
  const double D = ymax - ymin;
  const double v = 0.5 * lab.rate * D;
  set_velocity_ramped(W[kTop], {0.0, -v}, sim.time, lab.ramp_time(D));
  set_velocity_ramped(W[kBottom], {0.0, v}, sim.time, lab.ramp_time(D));
  Table t({"step", "time_s", "strain", "force_N_per_m", "stress_kPa", "bonds_intact",
           "broken_tensile", "broken_shear"});
  const int64_t every = lab.record_every(sim, lab.L.max_brazilian_strain);
  Lab::PeakWatch watch{lab.L.stop_below_peak_fraction, 0.1 * lab.L.max_brazilian_strain};
  if (lab.bonded(sim)) watch.watch_bonds(sim);
  auto record = [&](const step::Simulation& s, int64_t n) -> run::StopReason {
    if (n % every != 0) return {};
    const double e = (D - (W[kTop].p0.y - W[kBottom].p0.y)) / D;
    const double F = 0.5 * (push(W[kTop]) + push(W[kBottom]));
    const double st = 2.0 * F / (std::numbers::pi * D);
    t.add({static_cast<double>(s.step_count), s.time, e, F, st / 1e3,
           static_cast<double>(s.bonds_intact()), static_cast<double>(s.broken_tensile),
           static_cast<double>(s.broken_shear)});
    if (e >= lab.L.max_brazilian_strain) return run::StopReason::custom("max_brazilian_strain");
    if (watch.past(e, st)) return run::StopReason::custom("past_peak");
    return {};
  };
  const std::string reason =
      lab.run_stage(
             sim, f + ": squeeze", lab.max_loading_steps(sim, lab.L.max_brazilian_strain),
             [](step::Simulation&) {}, record)
          .text;
  if (t.rows() < 3) throw run::RunError(lab.sc.file + ": " + f + ": too few records of the curve");
  const auto& e = t.col("strain");
  const auto st = scaled(t.col("stress_kPa"), 1e3);
  std::vector<double> broken(t.rows());
  for (size_t k = 0; k < t.rows(); ++k)
    broken[k] = t.col("broken_tensile")[k] + t.col("broken_shear")[k];
  const auto fig = analysis::analyse_curve(e, st, nullptr, lab.L.modulus_fit_fraction, 0.05,
                                           lab.L.brazilian_crack_drop, &broken);
  // Rt: the stress at the initiation of the splitting crack (the paper's definition), the
  // end of the first loading branch; the platens may load the split halves further.
  json j = {{"test", "brazilian"},
            {"folder", f},
            {"tensile_strength_kPa", fig.first_peak / 1e3},
            {"peak_force_N_per_m", fig.first_peak * std::numbers::pi * D / 2.0},
            {"strain_at_peak", fig.strain_at_first_peak},
            {"max_stress_kPa", fig.peak / 1e3},
            {"strain_at_max_stress", fig.strain_at_peak},
            {"has_peak", fig.has_peak},
            {"diameter_m", D},
            {"particles", p.size()},
            {"loose_particles_left_out", loose},
            {"bonds_installed", bonds},
            {"inertial_number", lab.inertial(fig.peak)}};
  lab.common_figures(j, sim, reason);
  lab.finish_test(sim, f, t, "Brazilian test");
  return j;
}

}  // namespace claydem::lab::lab_test
