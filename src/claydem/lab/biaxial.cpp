// The biaxial test at one confining pressure P: consolidation to P by servo-controlled walls, then
// axial loading at the lab's rate with P held on the sides.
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

json biaxial(Lab& lab, const step::Simulation& base, double P, std::vector<BiaxialResult>& all) {
  const std::string f = lab.folder("biaxial_P" + io::human(P / 1e3) + "kPa");
  step::Simulation sim = base;
  auto& W = sim.walls;
  auto width = [&] { return W[kRight].p0.x - W[kLeft].p0.x; };
  auto height = [&] { return W[kTop].p0.y - W[kBottom].p0.y; };
  const double vcap = lab.rate * std::max(width(), height());
  for (int k = 0; k < 4; ++k) set_servo(W[k], 0.0, vcap);
  auto all_servo = [&](step::Simulation&) {
    W[kBottom].servo_target_N = W[kTop].servo_target_N = P * width();
    W[kLeft].servo_target_N = W[kRight].servo_target_N = P * height();
  };
  const double tol = 0.01 * std::max(P, 1e3);
  auto at_pressure = [&](const step::Simulation&) {
    return std::abs(push(W[kBottom]) / width() - P) < tol &&
           std::abs(push(W[kTop]) / width() - P) < tol &&
           std::abs(push(W[kLeft]) / height() - P) < tol &&
           std::abs(push(W[kRight]) / height() - P) < tol;
  };
  const run::StopReason r0 = lab.run_stage(sim, f + ": consolidate", lab.L.max_prepare_steps,
                                           all_servo, lab.settled(at_pressure));
  if (r0 == run::StopKind::kMaxSteps)
    lab.warn(f + ": consolidation to P = " + io::human(P / 1e3) + " kPa did not settle within " +
             std::to_string(lab.L.max_prepare_steps) + " steps (max_prepare_steps)");
  const double H0 = height(), W0 = width();
  const double v = 0.5 * lab.rate * H0;
  set_velocity_ramped(W[kTop], {0.0, -v}, sim.time, lab.ramp_time(H0));
  set_velocity_ramped(W[kBottom], {0.0, v}, sim.time, lab.ramp_time(H0));
  // lateral speed cap: ten times the axial platen speed (dilation and cracking after the
  // peak need fast lateral walls; the servo gain itself is the stable one)
  set_servo(W[kLeft], P * H0, 10.0 * v);
  set_servo(W[kRight], P * H0, 10.0 * v);
  auto lateral_servo = [&](step::Simulation&) {
    W[kLeft].servo_target_N = W[kRight].servo_target_N = P * height();
  };
  Table t({"step", "time_s", "axial_strain", "lateral_strain", "volumetric_strain", "sigma1_kPa",
           "sigma3_kPa", "deviator_kPa", "love_weber_syy_kPa", "love_weber_sxx_kPa",
           "love_weber_sxy_kPa", "bonds_intact", "broken_tensile", "broken_shear"});
  const int64_t every = lab.record_every(sim, lab.L.max_axial_strain);
  const double band = lab.d_max;
  Lab::PeakWatch watch{lab.L.stop_below_peak_fraction, 0.1 * lab.L.max_axial_strain};
  if (lab.bonded(sim)) watch.watch_bonds(sim);
  double servo_err = 0.0, servo_err_pre = 0.0, servo_sq = 0.0;
  int servo_n = 0;
  auto record = [&](const step::Simulation& s, int64_t n) -> run::StopReason {
    if (n % every != 0) return {};
    const double H = height(), Wd = width();
    const double ea = (H0 - H) / H0, el = (W0 - Wd) / W0, ev = 1.0 - H * Wd / (H0 * W0);
    const double s1 = 0.5 * (push(W[kTop]) + push(W[kBottom])) / Wd;
    const double s3 = 0.5 * (push(W[kLeft]) + push(W[kRight])) / H;
    const analysis::Stress2 lw =
        analysis::window_stress(s, {W[kLeft].p0.x + band, W[kBottom].p0.y + band},
                                {W[kRight].p0.x - band, W[kTop].p0.y - band});
    t.add({static_cast<double>(s.step_count), s.time, ea, el, ev, s1 / 1e3, s3 / 1e3,
           (s1 - s3) / 1e3, lw.yy / 1e3, lw.xx / 1e3, lw.xy / 1e3,
           static_cast<double>(s.bonds_intact()), static_cast<double>(s.broken_tensile),
           static_cast<double>(s.broken_shear)});
    if (P > 0.0 && t.rows() > 5) {
      servo_err = std::max(servo_err, std::abs(s3 - P) / P);
      servo_sq += (s3 - P) * (s3 - P) / (P * P);
      ++servo_n;
      if (s1 - s3 >= watch.peak) servo_err_pre = std::max(servo_err_pre, std::abs(s3 - P) / P);
    }
    if (ea >= lab.L.max_axial_strain) return run::StopReason::custom("max_axial_strain");
    if (watch.past(ea, s1 - s3)) return run::StopReason::custom("past_peak");
    return {};
  };
  const std::string reason =
      lab.run_stage(sim, f + ": shear", lab.max_loading_steps(sim, lab.L.max_axial_strain),
                    lateral_servo, record)
          .text;
  if (t.rows() < 3) throw run::RunError(lab.sc.file + ": " + f + ": too few records of the curve");
  const auto& ea = t.col("axial_strain");
  const auto q = scaled(t.col("deviator_kPa"), 1e3);
  const auto fig =
      analysis::analyse_curve(ea, q, &t.col("lateral_strain"), lab.L.modulus_fit_fraction);
  // failure state for the Mohr-Coulomb fit
  double fail_strain = fig.strain_at_peak;
  std::string failure = "peak";
  if (lab.L.failure_strain > 0.0) {
    fail_strain = lab.L.failure_strain;
    failure = "stress at axial strain " + io::human(fail_strain);
  } else if (!fig.has_peak) {
    fail_strain = ea.back();
    failure = "no peak: stress at the end, axial strain " + io::human(fail_strain);
  }
  const double s1f = 1e3 * analysis::value_at(ea, t.col("sigma1_kPa"), fail_strain);
  const double s3f = 1e3 * analysis::value_at(ea, t.col("sigma3_kPa"), fail_strain);
  const double lw_s1 = 1e3 * analysis::value_at(ea, t.col("love_weber_syy_kPa"), fail_strain);
  json j = {{"test", "biaxial"},
            {"folder", f},
            {"confining_pressure_kPa", P / 1e3},
            {"young_modulus_MPa", fig.modulus / 1e6},
            {"poisson_ratio", fig.poisson},
            {"peak_stress_kPa", fig.peak / 1e3},
            {"peak_stress_is", "deviator sigma1 - sigma3"},
            {"strain_at_peak", fig.strain_at_peak},
            {"has_peak", fig.has_peak},
            {"residual_stress_kPa", fig.residual / 1e3},
            {"failure_state", failure},
            {"sigma1_at_failure_kPa", s1f / 1e3},
            {"sigma3_at_failure_kPa", s3f / 1e3},
            {"love_weber_sigma1_at_failure_kPa", lw_s1 / 1e3},
            {"confining_error_max", servo_err},
            {"confining_error_max_to_peak", servo_err_pre},
            {"confining_error_rms", servo_n ? std::sqrt(servo_sq / servo_n) : 0.0},
            {"inertial_number", lab.inertial(P > 0.0 ? P : fig.peak)},
            {"initial_width_m", W0},
            {"initial_height_m", H0}};
  lab.common_figures(j, sim, reason);
  lab.finish_test(sim, f, t, "biaxial, P = " + io::human(P / 1e3) + " kPa");
  all.push_back({P, s1f, s3f, t});
  return j;
}

}  // namespace claydem::lab::lab_test
