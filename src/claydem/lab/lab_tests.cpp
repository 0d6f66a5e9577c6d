#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "claydem/analysis/average_stress.h"
#include "claydem/analysis/curves.h"
#include "claydem/io/number_text.h"
#include "claydem/io/render_png.h"
#include "claydem/io/results_csv.h"
#include "claydem/lab/lab_test.h"
#include "claydem/run/build.h"

namespace claydem::lab::lab_test {

run::StopReason Lab::run_stage(step::Simulation& sim, const std::string& name, int64_t max_steps,
                               const std::function<void(step::Simulation&)>& before,
                               const run::StopRule& stop) {
  sim.settings.local_damping = L.local_damping;
  sim.settings.dt = run::scenario_timestep(sc, sim);
  const double stable_dt = sim.estimate_timestep(1.0);
  run::BeforeEachStep control(before);
  run::SanityWatch sanity(sc.file, region, stable_dt, 100, 100);
  // a test of a series running side by side stops when another one has failed
  struct CancelWatch : run::StageObserver {
    const std::atomic<bool>* cancel;
    void going_on(run::StageView& v) override {
      if ((v.n & 255) == 0 && cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled{};
    }
  } cancel_watch;
  cancel_watch.cancel = cancel;
  run::StageLoop loop(sim, name, sc.file, opt.quiet);
  loop.observe(control).observe(sanity).observe(cancel_watch);
  loop.budget(max_steps, 0.0, true);
  loop.stop_when([&](const step::Simulation& s, int64_t n) {
    run::StopReason r = stop(s, n);
    if (!r && n >= max_steps) r = run::StopKind::kMaxSteps;
    return r;
  });
  const run::StageRecord rec = loop.run();
  total_steps += rec.steps;
  stages.push_back(rec.to_json());
  return rec.stop;
}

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

double sample_width(const step::Simulation& s) {
  const core::Box box = core::bounding_box(s.particles);
  return box.x1 - box.x0;
}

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

json unconfined(Lab& lab, const step::Simulation& base, Table& t) {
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

json tension(Lab& lab, const step::Simulation& base, Table& out) {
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

json brazilian(Lab& lab, const step::Simulation& base) {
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
