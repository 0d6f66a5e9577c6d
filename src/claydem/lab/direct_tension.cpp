// Direct tension: the sample released, its top and bottom bands gripped, then pulled apart.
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

json tension(Lab& lab, const step::Simulation& base, double, std::vector<BiaxialResult>&) {
  Table out({"step", "time_s", "strain", "lateral_strain", "stress_kPa", "bonds_intact",
             "broken_tensile", "broken_shear"});
  const std::string f = lab.folder("tension");
  step::Simulation sim = base;
  // The sample is released first (walls removed, free), so that the grips take it at
  // rest with no residual stress; then the bands are gripped.
  sim.walls.clear();
  sim.rebuild();
  const run::StopReason r0 = lab.run_stage(
      sim, f + ": relax", lab.L.max_prepare_steps, [](step::Simulation&) {},
      lab.settled([](const step::Simulation&) { return true; }));
  if (r0 == run::StopKind::kMaxSteps)
    lab.warn(f + ": the relaxation did not settle (max_prepare_steps)");
  auto& p = sim.particles;
  double y0 = 1e300, y1 = -1e300;
  for (size_t i = 0; i < p.size(); ++i) {
    y0 = std::min(y0, p.y[i] - p.r[i]);
    y1 = std::max(y1, p.y[i] + p.r[i]);
  }
  const double band = lab.L.grip_band_diameters * lab.d_mean;
  if (y1 - y0 <= 3.0 * band)
    throw scenario::InputError(
        lab.sc.file + ": [lab] grip_band_diameters = " + io::human(lab.L.grip_band_diameters) +
        ": the two grips would cover more than 2/3 of the sample height; "
        "allowed: grips below a third of the height each");
  std::vector<int8_t> grip(p.size(), 0);  // by id: 1 top, -1 bottom
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.y[i] > y1 - band) grip[p.id[i]] = 1;
    if (p.y[i] < y0 + band) grip[p.id[i]] = -1;
  }
  const uint8_t all = core::kFixVx | core::kFixVy | core::kFixSpin;
  for (size_t i = 0; i < p.size(); ++i)
    if (grip[p.id[i]] != 0) {
      p.fixity[i] = all;
      p.vx[i] = p.vy[i] = p.omega[i] = 0.0;
    }
  const double L0 = (y1 - band) - (y0 + band);
  const double width0 = sample_width(sim);
  const double v = 0.5 * lab.rate * L0;
  auto grip_state = [&](const step::Simulation& s, int8_t which, double& mean_y, double& fy) {
    const auto& q = s.particles;
    double sy = 0.0, sf = 0.0;
    int n = 0;
    for (size_t i = 0; i < q.size(); ++i)
      if (grip[q.id[i]] == which) {
        sy += q.y[i];
        sf += q.fy[i];
        ++n;
      }
    mean_y = n ? sy / n : 0.0;
    fy = sf;
  };
  double top0, bot0, ftmp;
  grip_state(sim, 1, top0, ftmp);
  grip_state(sim, -1, bot0, ftmp);
  const double t_start = sim.time, ramp = lab.ramp_time(y1 - y0);
  auto grips = [&](step::Simulation& s) {  // the grips' speed, ramped from rest
    const double vn = v * std::min(1.0, (s.time - t_start) / ramp);
    auto& q = s.particles;
    for (size_t i = 0; i < q.size(); ++i)
      if (grip[q.id[i]] != 0) q.vy[i] = grip[q.id[i]] * vn;
  };
  const SideBands bands(sim, lab.d_max);
  Table& t = out;
  const int64_t every = lab.record_every(sim, lab.L.max_tensile_strain);
  Lab::PeakWatch watch{lab.L.stop_below_peak_fraction, 0.1 * lab.L.max_tensile_strain};
  if (lab.bonded(sim)) watch.watch_bonds(sim);
  auto record = [&](const step::Simulation& s, int64_t n) -> run::StopReason {
    if (n % every != 0) return {};
    double yt, yb, ft, fb;
    grip_state(s, 1, yt, ft);
    grip_state(s, -1, yb, fb);
    const double e = ((yt - top0) - (yb - bot0)) / L0;
    const double st = 0.5 * (-ft + fb) / width0;  // the sample pulls the top grip down
    t.add({static_cast<double>(s.step_count), s.time, e, bands.strain(s, width0), st / 1e3,
           static_cast<double>(s.bonds_intact()), static_cast<double>(s.broken_tensile),
           static_cast<double>(s.broken_shear)});
    if (e >= lab.L.max_tensile_strain) return run::StopReason::custom("max_tensile_strain");
    if (watch.past(e, st)) return run::StopReason::custom("past_peak");
    return {};
  };
  const std::string reason =
      lab.run_stage(sim, f + ": pull", lab.max_loading_steps(sim, lab.L.max_tensile_strain), grips,
                    record)
          .text;
  if (t.rows() < 3) throw run::RunError(lab.sc.file + ": " + f + ": too few records of the curve");
  const auto& e = t.col("strain");
  const auto st = scaled(t.col("stress_kPa"), 1e3);
  const auto fig = analysis::analyse_curve(e, st, nullptr, lab.L.modulus_fit_fraction);
  json j = {{"test", "tension"},
            {"folder", f},
            {"tensile_strength_kPa", fig.peak / 1e3},
            {"strain_at_peak", fig.strain_at_peak},
            {"young_modulus_MPa", fig.modulus / 1e6},
            {"has_peak", fig.has_peak},
            {"inertial_number", lab.inertial(fig.peak)},
            {"free_length_m", L0},
            {"initial_width_m", width0},
            {"grip_band_m", band}};
  lab.common_figures(j, sim, reason);
  lab.finish_test(sim, f, t, "direct tension");
  return j;
}

}  // namespace claydem::lab::lab_test
