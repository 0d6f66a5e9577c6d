// Unconfined compression: the lateral walls removed, the platens seated, then axial loading.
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

json unconfined(Lab& lab, const step::Simulation& base, double, std::vector<BiaxialResult>&) {
  Table t({"step", "time_s", "axial_strain", "lateral_strain", "stress_kPa", "bonds_intact",
           "broken_tensile", "broken_shear"});
  const std::string f = lab.folder("unconfined");
  step::Simulation sim = base;
  sim.walls.resize(2);  // bottom and top platens stay
  sim.rebuild();
  auto& W = sim.walls;
  auto height = [&] { return W[kTop].p0.y - W[kBottom].p0.y; };
  const double W0 = lab.hi.x - lab.lo.x;
  const double seat = lab.L.seating_stress_Pa;
  set_servo(W[kBottom], seat * W0, lab.rate * height());
  set_servo(W[kTop], seat * W0, lab.rate * height());
  auto seated = [&](const step::Simulation&) {
    const double tol = 0.05 * std::max(seat, 100.0);
    return std::abs(push(W[kBottom]) / W0 - seat) < tol &&
           std::abs(push(W[kTop]) / W0 - seat) < tol;
  };
  const run::StopReason r0 = lab.run_stage(
      sim, f + ": relax", lab.L.max_prepare_steps, [](step::Simulation&) {}, lab.settled(seated));
  if (r0 == run::StopKind::kMaxSteps)
    lab.warn(f + ": the relaxation did not settle (max_prepare_steps)");
  const double H0 = height(), width0 = sample_width(sim);
  const SideBands bands(sim, lab.d_max);
  const double v = 0.5 * lab.rate * H0;
  set_velocity_ramped(W[kTop], {0.0, -v}, sim.time, lab.ramp_time(H0));
  set_velocity_ramped(W[kBottom], {0.0, v}, sim.time, lab.ramp_time(H0));
  const int64_t every = lab.record_every(sim, lab.L.max_axial_strain);
  Lab::PeakWatch watch{lab.L.stop_below_peak_fraction, 0.1 * lab.L.max_axial_strain};
  if (lab.bonded(sim)) watch.watch_bonds(sim);
  auto record = [&](const step::Simulation& s, int64_t n) -> run::StopReason {
    if (n % every != 0) return {};
    const double ea = (H0 - height()) / H0;
    const double st = 0.5 * (push(W[kTop]) + push(W[kBottom])) / width0;
    t.add({static_cast<double>(s.step_count), s.time, ea, bands.strain(s, width0), st / 1e3,
           static_cast<double>(s.bonds_intact()), static_cast<double>(s.broken_tensile),
           static_cast<double>(s.broken_shear)});
    if (ea >= lab.L.max_axial_strain) return run::StopReason::custom("max_axial_strain");
    if (watch.past(ea, st)) return run::StopReason::custom("past_peak");
    return {};
  };
  const std::string reason =
      lab.run_stage(
             sim, f + ": compress", lab.max_loading_steps(sim, lab.L.max_axial_strain),
             [](step::Simulation&) {}, record)
          .text;
  if (t.rows() < 3) throw run::RunError(lab.sc.file + ": " + f + ": too few records of the curve");
  const auto& ea = t.col("axial_strain");
  const auto st = scaled(t.col("stress_kPa"), 1e3);
  const auto fig =
      analysis::analyse_curve(ea, st, &t.col("lateral_strain"), lab.L.modulus_fit_fraction);
  json j = {{"test", "unconfined"},
            {"folder", f},
            {"young_modulus_MPa", fig.modulus / 1e6},
            {"poisson_ratio", fig.poisson},
            {"peak_stress_kPa", fig.peak / 1e3},
            {"strain_at_peak", fig.strain_at_peak},
            {"has_peak", fig.has_peak},
            {"inertial_number", lab.inertial(fig.peak)},
            {"initial_width_m", width0},
            {"initial_height_m", H0}};
  lab.common_figures(j, sim, reason);
  lab.finish_test(sim, f, t, "unconfined compression");
  return j;
}

}  // namespace claydem::lab::lab_test
