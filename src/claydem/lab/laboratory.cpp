#include "claydem/lab/laboratory.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "claydem/analysis/average_stress.h"
#include "claydem/analysis/curves.h"
#include "claydem/analysis/mohr_coulomb.h"
#include "claydem/io/output_dir.h"
#include "claydem/io/scenario_reader.h"
#include "claydem/io/render_png.h"
#include "claydem/lab/build.h"
#include "claydem/lab/figures.h"
#include "claydem/lab/run_common.h"

namespace claydem::lab {

namespace {

using Clock = std::chrono::steady_clock;
using core::Vec2;
using nlohmann::json;

enum WallIndex { kBottom = 0, kTop = 1, kLeft = 2, kRight = 3 };

// Normal force the particles exert on a wall (positive when they push on it), N/m.
double push(const core::Wall& w) { return -dot(w.force, w.normal); }

void set_servo(core::Wall& w, double target_N, double vmax) {
  w.control = core::WallControl::kServo;
  w.servo_target_N = target_N;
  w.servo_max_speed = vmax;
  w.servo_gain_factor = 0.5;
}

void set_velocity(core::Wall& w, Vec2 v) {
  w.control = core::WallControl::kVelocity;
  w.ramp_duration = 0.0;
  w.velocity = v;
}

// From rest to v linearly over `ramp` seconds from time t0 (a loading platen's start).
void set_velocity_ramped(core::Wall& w, Vec2 v, double t0, double ramp) {
  w.control = core::WallControl::kVelocity;
  w.velocity = {0.0, 0.0};
  w.ramp_from = {0.0, 0.0};
  w.ramp_to = v;
  w.ramp_t0 = t0;
  w.ramp_duration = ramp;
}

// A test's recorded curve: named columns of numbers, one row per record.
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  explicit Table(std::vector<std::string> n) : names(std::move(n)), cols(names.size()) {}
  void add(std::initializer_list<double> row) {
    size_t k = 0;
    for (double v : row) cols[k++].push_back(v);
  }
  const std::vector<double>& col(const std::string& n) const {
    for (size_t k = 0; k < names.size(); ++k)
      if (names[k] == n) return cols[k];
    throw std::logic_error("no column " + n);
  }
  size_t rows() const { return cols.empty() ? 0 : cols[0].size(); }
  void write(const std::string& path) const {
    std::ofstream o(path);
    o << std::setprecision(10);
    for (size_t k = 0; k < names.size(); ++k) o << (k ? "," : "") << names[k];
    o << "\n";
    for (size_t r = 0; r < rows(); ++r) {
      for (size_t k = 0; k < names.size(); ++k) o << (k ? "," : "") << cols[k][r];
      o << "\n";
    }
    o.close();
    if (!o) throw std::runtime_error("cannot write " + path + " (disk full?)");
  }
};

std::vector<double> scaled(const std::vector<double>& v, double f) {
  std::vector<double> out(v.size());
  for (size_t k = 0; k < v.size(); ++k) out[k] = f * v[k];
  return out;
}

// Thrown by a test stopped because another test of its series failed.
struct Cancelled {};

// State shared by the tests of one run.
struct Lab {
  const io::Scenario& sc;
  const io::LabSpec& L;
  const RunOptions& opt;
  io::OutputDir* dir = nullptr;  // outputs go to dir / prefix
  std::string prefix;
  int32_t mat = 0;
  double rho = 0.0;
  double d_mean = 0.0, d_max = 0.0;  // equivalent body diameters (disc, or cluster area)
  double rate = 0.0;                 // strain rate, 1/s
  double wave_speed = 0.0;           // sqrt(contact kn / rho), m/s
  Vec2 lo, hi;                       // sample box
  Region region{};
  json stages = json::array();
  json warnings = json::array();
  int64_t total_steps = 0;
  Clock::time_point last_progress = Clock::now();
  // Set when another test of a series running side by side has failed: this one stops
  // at its next check (no point finishing a series whose result is an error).
  const std::atomic<bool>* cancel = nullptr;

  Lab(const io::Scenario& s, const RunOptions& o) : sc(s), L(s.lab), opt(o) {}

  std::string path(const std::string& name) const { return dir->path(prefix + name); }

  void warn(const std::string& w) {
    warnings.push_back(w);
    std::fprintf(stderr, "claydem: warning: %s\n", w.c_str());  // even with --quiet
  }

  bool bonded(const step::Simulation& sim) const { return sim.law(mat, mat).bondable(); }

  // check_sane, its message naming the stage (and so the test) that failed
  void sane(const step::Simulation& sim, double stable_dt, const std::string& stage) const {
    try {
      check_sane(sim, sc, stable_dt, region);
    } catch (const RunError& e) {
      throw RunError(std::string(e.what()) + " (in stage " + stage + ")");
    }
  }

  // Runs steps until stop(sim, n) returns a reason (or max_steps); before(sim) runs
  // before each step (controllers). Logs the stage in `stages`.
  template <class Before, class Stop>
  std::string run_stage(step::Simulation& sim, const std::string& name, int64_t max_steps,
                        Before&& before, Stop&& stop) {
    sim.settings.local_damping = L.local_damping;
    sim.settings.dt = scenario_timestep(sc, sim);
    const double stable_dt = sim.estimate_timestep(1.0);
    const int64_t step0 = sim.step_count;
    const double t0 = sim.time;
    const auto w0 = Clock::now();
    std::string reason;
    for (;;) {
      before(sim);
      try {
        sim.step();
      } catch (const step::BlowUpError& e) {
        throw RunError(sc.file + ": the run blew up in stage " + name + ": " + e.what());
      }
      const int64_t n = sim.step_count - step0;
      if (n % 100 == 0) sane(sim, stable_dt, name);
      reason = stop(sim, n);
      if (!reason.empty()) break;
      if (n >= max_steps) {
        reason = "max_steps";
        break;
      }
      if ((n & 255) == 0) {
        if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled{};
        if (!opt.quiet) progress_line(last_progress, w0, name, n, sim.time - t0, sim);
      }
    }
    sane(sim, stable_dt, name);
    const int64_t n = sim.step_count - step0;
    const double el = std::chrono::duration<double>(Clock::now() - w0).count();
    if (!opt.quiet)
      std::fprintf(stderr, "\r[%s] done: %lld steps, %s s simulated, %s s wall (%s)%20s\n",
                   name.c_str(), static_cast<long long>(n), human(sim.time - t0).c_str(),
                   human(el).c_str(), reason.c_str(), "");
    total_steps += n;
    stages.push_back({{"name", name},
                      {"steps", n},
                      {"simulated_time_s", sim.time - t0},
                      {"wall_time_s", el},
                      {"timestep_s", sim.settings.dt},
                      {"stop_reason", reason},
                      {"unbalanced_ratio", sim.unbalanced_ratio()}});
    return reason;
  }

  // Steps the loading stage is expected to take, and the record interval for ~rows rows.
  int64_t record_every(const step::Simulation& sim, double max_strain) const {
    const double dt = scenario_timestep(sc, sim);
    const double steps = max_strain / (rate * dt);
    return std::max<int64_t>(1, static_cast<int64_t>(steps / static_cast<double>(L.rows)));
  }
  int64_t max_loading_steps(const step::Simulation& sim, double max_strain) const {
    const double dt = scenario_timestep(sc, sim);
    return static_cast<int64_t>(1.5 * max_strain / (rate * dt)) + 1000;
  }

  // A relaxation is done when the unbalanced-force ratio is below 1e-3 (checked every
  // 100 steps, after 200) and `extra` holds.
  template <class Extra>
  auto settled(Extra&& extra) {
    return [extra](const step::Simulation& s, int64_t n) -> std::string {
      if (n < 200 || n % 100 != 0) return "";
      if (!extra(s)) return "";
      return s.unbalanced_ratio() < 1e-3 ? "unbalanced_ratio" : "";
    };
  }

  std::string folder(const std::string& name) {
    std::filesystem::create_directories(path(name));
    return name;
  }

  // Loading starts from rest over two transit times of an elastic wave through the
  // sample (length L): a platen started at full speed at once sends a stress wave
  // rho c v through the sample, comparable to the strength of a weak clay.
  double ramp_time(double L) const { return 2.0 * L / wave_speed; }

  double inertial(double sigma) const {
    return sigma > 0.0 ? rate * d_mean * std::sqrt(rho / sigma) : 0.0;
  }

  // Stops a loading stage past its peak: the stress increment has fallen below
  // stop_below_peak_fraction of the peak increment, at a strain beyond 1.2 x the strain
  // at the peak and beyond a tenth of the maximum strain (not on the first records), and,
  // in a bonded sample, once bonds have broken since the start of loading (a drop with
  // no failure is seating noise, not a peak).
  struct PeakWatch {
    double fraction, min_strain;
    const step::Simulation* sim = nullptr;  // bonded sample: failures are counted
    int64_t broken0 = 0;
    void watch_bonds(const step::Simulation& s) {
      sim = &s;
      broken0 = s.broken_tensile + s.broken_shear;
    }
    double s0 = 0.0, peak = -1e300, strain_peak = 0.0;
    bool first = true;
    bool past(double strain, double stress) {
      if (first) {
        s0 = stress;
        first = false;
      }
      if (stress > peak) {
        peak = stress;
        strain_peak = strain;
      }
      return fraction > 0.0 && strain > min_strain && strain > 1.2 * strain_peak &&
             peak > s0 && stress - s0 < fraction * (peak - s0) &&
             (!sim || sim->broken_tensile + sim->broken_shear > broken0);
    }
  };

  void common_figures(json& j, const step::Simulation& sim, const std::string& reason) const {
    j["strain_rate_per_s"] = rate;
    j["broken_bonds_tensile"] = sim.broken_tensile;
    j["broken_bonds_shear"] = sim.broken_shear;
    j["bonds_yielded_in_shear"] = sim.bonds_yielded();
    j["stop_reason"] = reason;
    j["state_hash"] = std::to_string(sim.state_hash());  // the test's final state
  }

  void finish_test(const step::Simulation& sim, const std::string& f, const Table& t,
                   const std::string& title) {
    t.write(path(f + "/history.csv"));
    write_events(sim, path(f + "/events.csv"));
    io::render_png(sim, path(f + "/final.png"),
                   title + "  (" + std::to_string(sim.broken_tensile + sim.broken_shear) +
                       " broken bonds)");
  }
};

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
    double x0 = 1e300, x1 = -1e300;
    for (size_t i = 0; i < p.size(); ++i) {
      x0 = std::min(x0, p.x[i] - p.r[i]);
      x1 = std::max(x1, p.x[i] + p.r[i]);
    }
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
  const auto& p = s.particles;
  double x0 = 1e300, x1 = -1e300;
  for (size_t i = 0; i < p.size(); ++i) {
    x0 = std::min(x0, p.x[i] - p.r[i]);
    x1 = std::max(x1, p.x[i] + p.r[i]);
  }
  return x1 - x0;
}

struct BiaxialResult {
  double pressure, s1, s3;
  Table table;
};

json biaxial(Lab& lab, const step::Simulation& base, double P, std::vector<BiaxialResult>& all) {
  const std::string f = lab.folder("biaxial_P" + human(P / 1e3) + "kPa");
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
  const std::string r0 = lab.run_stage(sim, f + ": consolidate", lab.L.max_prepare_steps,
                                       all_servo, lab.settled(at_pressure));
  if (r0 == "max_steps")
    lab.warn(f + ": consolidation to P = " + human(P / 1e3) + " kPa did not settle within " +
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
  auto record = [&](const step::Simulation& s, int64_t n) -> std::string {
    if (n % every != 0) return "";
    const double H = height(), Wd = width();
    const double ea = (H0 - H) / H0, el = (W0 - Wd) / W0, ev = 1.0 - H * Wd / (H0 * W0);
    const double s1 = 0.5 * (push(W[kTop]) + push(W[kBottom])) / Wd;
    const double s3 = 0.5 * (push(W[kLeft]) + push(W[kRight])) / H;
    const analysis::Stress2 lw = analysis::window_stress(
        s, {W[kLeft].p0.x + band, W[kBottom].p0.y + band},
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
    if (ea >= lab.L.max_axial_strain) return "max_axial_strain";
    if (watch.past(ea, s1 - s3)) return "past_peak";
    return "";
  };
  const std::string reason =
      lab.run_stage(sim, f + ": shear", lab.max_loading_steps(sim, lab.L.max_axial_strain),
                    lateral_servo, record);
  if (t.rows() < 3) throw RunError(lab.sc.file + ": " + f + ": too few records of the curve");
  const auto& ea = t.col("axial_strain");
  const auto q = scaled(t.col("deviator_kPa"), 1e3);
  const auto fig =
      analysis::analyse_curve(ea, q, &t.col("lateral_strain"), lab.L.modulus_fit_fraction);
  // failure state for the Mohr-Coulomb fit
  double fail_strain = fig.strain_at_peak;
  std::string failure = "peak";
  if (lab.L.failure_strain > 0.0) {
    fail_strain = lab.L.failure_strain;
    failure = "stress at axial strain " + human(fail_strain);
  } else if (!fig.has_peak) {
    fail_strain = ea.back();
    failure = "no peak: stress at the end, axial strain " + human(fail_strain);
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
  lab.finish_test(sim, f, t, "biaxial, P = " + human(P / 1e3) + " kPa");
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
  const std::string r0 = lab.run_stage(
      sim, f + ": relax", lab.L.max_prepare_steps, [](step::Simulation&) {}, lab.settled(seated));
  if (r0 == "max_steps") lab.warn(f + ": the relaxation did not settle (max_prepare_steps)");
  const double H0 = height(), width0 = sample_width(sim);
  const SideBands bands(sim, lab.d_max);
  const double v = 0.5 * lab.rate * H0;
  set_velocity_ramped(W[kTop], {0.0, -v}, sim.time, lab.ramp_time(H0));
  set_velocity_ramped(W[kBottom], {0.0, v}, sim.time, lab.ramp_time(H0));
  const int64_t every = lab.record_every(sim, lab.L.max_axial_strain);
  Lab::PeakWatch watch{lab.L.stop_below_peak_fraction, 0.1 * lab.L.max_axial_strain};
  if (lab.bonded(sim)) watch.watch_bonds(sim);
  auto record = [&](const step::Simulation& s, int64_t n) -> std::string {
    if (n % every != 0) return "";
    const double ea = (H0 - height()) / H0;
    const double st = 0.5 * (push(W[kTop]) + push(W[kBottom])) / width0;
    t.add({static_cast<double>(s.step_count), s.time, ea, bands.strain(s, width0), st / 1e3,
           static_cast<double>(s.bonds_intact()), static_cast<double>(s.broken_tensile),
           static_cast<double>(s.broken_shear)});
    if (ea >= lab.L.max_axial_strain) return "max_axial_strain";
    if (watch.past(ea, st)) return "past_peak";
    return "";
  };
  const std::string reason = lab.run_stage(
      sim, f + ": compress", lab.max_loading_steps(sim, lab.L.max_axial_strain),
      [](step::Simulation&) {}, record);
  if (t.rows() < 3) throw RunError(lab.sc.file + ": " + f + ": too few records of the curve");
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
  const std::string r0 = lab.run_stage(sim, f + ": relax", lab.L.max_prepare_steps,
                                       [](step::Simulation&) {},
                                       lab.settled([](const step::Simulation&) { return true; }));
  if (r0 == "max_steps") lab.warn(f + ": the relaxation did not settle (max_prepare_steps)");
  auto& p = sim.particles;
  double y0 = 1e300, y1 = -1e300;
  for (size_t i = 0; i < p.size(); ++i) {
    y0 = std::min(y0, p.y[i] - p.r[i]);
    y1 = std::max(y1, p.y[i] + p.r[i]);
  }
  const double band = lab.L.grip_band_diameters * lab.d_mean;
  if (y1 - y0 <= 3.0 * band)
    throw io::InputError(lab.sc.file + ": [lab] grip_band_diameters = " +
                         human(lab.L.grip_band_diameters) +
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
  auto record = [&](const step::Simulation& s, int64_t n) -> std::string {
    if (n % every != 0) return "";
    double yt, yb, ft, fb;
    grip_state(s, 1, yt, ft);
    grip_state(s, -1, yb, fb);
    const double e = ((yt - top0) - (yb - bot0)) / L0;
    const double st = 0.5 * (-ft + fb) / width0;  // the sample pulls the top grip down
    t.add({static_cast<double>(s.step_count), s.time, e, bands.strain(s, width0), st / 1e3,
           static_cast<double>(s.bonds_intact()), static_cast<double>(s.broken_tensile),
           static_cast<double>(s.broken_shear)});
    if (e >= lab.L.max_tensile_strain) return "max_tensile_strain";
    if (watch.past(e, st)) return "past_peak";
    return "";
  };
  const std::string reason = lab.run_stage(
      sim, f + ": pull", lab.max_loading_steps(sim, lab.L.max_tensile_strain), grips, record);
  if (t.rows() < 3) throw RunError(lab.sc.file + ": " + f + ": too few records of the curve");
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
    const int32_t big = static_cast<int32_t>(std::max_element(size.begin(), size.end()) -
                                             size.begin());
    std::vector<int32_t> body;  // in id order (the new store is in id order)
    std::vector<int32_t> new_by_id(p.size());
    for (size_t i = 0; i < p.size(); ++i) new_by_id[p.id[i]] = static_cast<int32_t>(i);
    for (size_t k = 0; k < kept.size(); ++k)
      if (find(new_by_id[k]) == big) body.push_back(kept[k]);
    loose = kept.size() - body.size();
    if (loose > 0) bonds = make(body);
  }
  const std::string r0 = lab.run_stage(sim, f + ": relax", lab.L.max_prepare_steps,
                                       [](step::Simulation&) {},
                                       lab.settled([](const step::Simulation&) { return true; }));
  if (r0 == "max_steps") lab.warn(f + ": the relaxation did not settle (max_prepare_steps)");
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
  auto record = [&](const step::Simulation& s, int64_t n) -> std::string {
    if (n % every != 0) return "";
    const double e = (D - (W[kTop].p0.y - W[kBottom].p0.y)) / D;
    const double F = 0.5 * (push(W[kTop]) + push(W[kBottom]));
    const double st = 2.0 * F / (std::numbers::pi * D);
    t.add({static_cast<double>(s.step_count), s.time, e, F, st / 1e3,
           static_cast<double>(s.bonds_intact()), static_cast<double>(s.broken_tensile),
           static_cast<double>(s.broken_shear)});
    if (e >= lab.L.max_brazilian_strain) return "max_brazilian_strain";
    if (watch.past(e, st)) return "past_peak";
    return "";
  };
  const std::string reason = lab.run_stage(
      sim, f + ": squeeze", lab.max_loading_steps(sim, lab.L.max_brazilian_strain),
      [](step::Simulation&) {}, record);
  if (t.rows() < 3) throw RunError(lab.sc.file + ": " + f + ": too few records of the curve");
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


}  // namespace

struct Laboratory::Impl {
  io::Scenario sc;
  RunOptions opt;
  Lab ctx;
  step::Simulation base;
  int64_t bonds = 0;
  double coordination = 0.0;
  double sigma_ref = 0.0, i_est = 0.0;
  std::string sigma_ref_is;
  Impl(const io::Scenario& s, const RunOptions& o) : sc(s), opt(o), ctx(sc, opt) {}
};

Laboratory::Laboratory(const io::Scenario& scenario, const RunOptions& options)
    : impl_(std::make_unique<Impl>(scenario, options)) {
  const io::Scenario& sc = impl_->sc;
  const RunOptions& opt = impl_->opt;
  const io::LabSpec& L = sc.lab;
  Lab& lab = impl_->ctx;
  step::Simulation& base = impl_->base;
  base = build_simulation(sc, opt.quiet);
  const auto& g = sc.erdf[0].spec;
  lab.mat = sc.erdf[0].material;
  lab.rho = sc.materials[lab.mat].density;
  lab.lo = g.lo;
  lab.hi = g.hi;
  {
    const auto& p = base.particles;
    const auto& cl = base.clusters;
    double sum = 0.0;
    int64_t n = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.body[i] < 0) {
        sum += 2.0 * p.r[i];
        lab.d_max = std::max(lab.d_max, 2.0 * p.r[i]);
        ++n;
      }
    for (size_t b = 0; b < cl.size(); ++b) {
      const double d = 2.0 * std::sqrt(cl.mass[b] / (lab.rho * std::numbers::pi));
      sum += d;
      ++n;
    }
    for (size_t i = 0; i < p.size(); ++i)
      if (p.body[i] >= 0) lab.d_max = std::max(lab.d_max, 2.0 * p.r[i]);
    lab.d_mean = sum / static_cast<double>(n);
  }
  lab.region = model_region(base);
  lab.wave_speed = std::sqrt(base.law(lab.mat, lab.mat).kn / lab.rho);
  // loading rate
  const contact::PairLaw& law = base.law(lab.mat, lab.mat);
  double& sigma_ref = impl_->sigma_ref;
  std::string& sigma_ref_is = impl_->sigma_ref_is;
  for (double P : L.pressures_Pa)
    if (P > 0.0 && (sigma_ref == 0.0 || P < sigma_ref)) {
      sigma_ref = P;
      sigma_ref_is = "smallest confining pressure";
    }
  if (law.bondable() && law.an > 0.0 && (sigma_ref == 0.0 || law.an / 4.0 < sigma_ref)) {
    sigma_ref = law.an / 4.0;
    sigma_ref_is = "bond strength scale a_n/4";
  }
  if (sigma_ref == 0.0) {
    sigma_ref = g.stress_Pa;
    sigma_ref_is = "ERDF stress";
  }
  lab.rate = L.strain_rate > 0.0 ? L.strain_rate
                                 : L.inertial_number / (lab.d_mean * std::sqrt(lab.rho / sigma_ref));
  impl_->i_est = lab.inertial(sigma_ref);
  if (impl_->i_est > kQuasiStaticInertialNumber) {
    std::ostringstream m;
    m << sc.file << ": [lab] strain rate " << lab.rate << " /s gives the inertial number I = "
      << impl_->i_est << " at sigma_ref = " << sigma_ref / 1e3 << " kPa (" << sigma_ref_is
      << "), above the quasi-static bound " << kQuasiStaticInertialNumber
      << ": the results depend on the loading rate (lower strain_rate_per_s)";
    lab.warn(m.str());
  }
  // preparation: platens on the box, servo to the ERDF stress, bonds
  base.walls = {core::line_wall("bottom", {g.lo.x, g.lo.y}, {0.0, 1.0}, L.platen),
                core::line_wall("top", {g.lo.x, g.hi.y}, {0.0, -1.0}, L.platen),
                core::line_wall("left", {g.lo.x, g.lo.y}, {1.0, 0.0}, L.platen),
                core::line_wall("right", {g.hi.x, g.lo.y}, {-1.0, 0.0}, L.platen)};
  base.rebuild();
  {
    auto& W = base.walls;
    const double vcap = lab.rate * std::max(g.hi.x - g.lo.x, g.hi.y - g.lo.y);
    for (int k = 0; k < 4; ++k) set_servo(W[k], 0.0, vcap);
    const double s = g.stress_Pa;
    auto servo = [&](step::Simulation&) {
      W[kBottom].servo_target_N = W[kTop].servo_target_N = s * (W[kRight].p0.x - W[kLeft].p0.x);
      W[kLeft].servo_target_N = W[kRight].servo_target_N = s * (W[kTop].p0.y - W[kBottom].p0.y);
    };
    const std::string r = lab.run_stage(base, "stabilise", L.max_prepare_steps, servo,
                                        lab.settled([](const step::Simulation&) { return true; }));
    if (r == "max_steps") lab.warn("stabilise: the sample did not settle (max_prepare_steps)");
    for (int k = 0; k < 4; ++k) set_velocity(W[k], {0.0, 0.0});
  }
  impl_->bonds = lab.bonded(base) ? base.install_bonds(lab.mat, lab.mat, 0.0) : 0;
  size_t bodies = base.clusters.size();
  for (int32_t b : base.particles.body) bodies += b < 0;
  impl_->coordination = 2.0 * static_cast<double>(base.contacts_touching()) /
                        static_cast<double>(bodies);
}

Laboratory::~Laboratory() = default;

const step::Simulation& Laboratory::sample() const { return impl_->base; }

json Laboratory::run_tests(const io::Scenario& laws, io::OutputDir& dir,
                           const std::string& prefix) const {
  const io::Scenario& sc = impl_->sc;
  const io::LabSpec& L = sc.lab;
  Lab lab = impl_->ctx;  // a copy: stages and warnings of the preparation, then this run's
  lab.dir = &dir;
  lab.prefix = prefix;
  lab.total_steps = 0;
  step::Simulation base = impl_->base;
  install_laws(laws, base);
  lab.wave_speed = std::sqrt(base.law(lab.mat, lab.mat).kn / lab.rho);
  if (!prefix.empty()) std::filesystem::create_directories(dir.path(prefix));
  const auto& g = sc.erdf[0].spec;
  const auto& gen = base.generation_reports.at(0);
  const int64_t bonds = impl_->bonds;
  const double coordination = impl_->coordination;
  const double sigma_ref = impl_->sigma_ref, i_est = impl_->i_est;
  const std::string& sigma_ref_is = impl_->sigma_ref_is;
  // The series: one job per test (a biaxial test per confining pressure), in the order
  // the scenario names them. Each job runs on its own copy of the sample with its own
  // Lab record (stages, warnings, steps), merged in job order afterwards.
  struct Job {
    io::LabTest kind;
    double pressure = 0.0;
  };
  std::vector<Job> jobs;
  for (io::LabTest kind : L.tests) {
    if (kind == io::LabTest::kBiaxial)
      for (double P : L.pressures_Pa) jobs.push_back({kind, P});
    else
      jobs.push_back({kind, 0.0});
  }
  const size_t nj = jobs.size();
  std::vector<json> results(nj);
  Lab fresh = lab;  // the preparation's stages and warnings stay in `lab` alone
  fresh.stages = json::array();
  fresh.warnings = json::array();
  std::vector<Lab> labs(nj, fresh);
  std::vector<std::vector<BiaxialResult>> biax_of(nj);
  std::vector<std::exception_ptr> errors(nj);
  std::atomic<bool> failed{false};
  for (auto& lk : labs) lk.cancel = &failed;
  auto run_job = [&](size_t k) {
    Lab& lk = labs[k];
    if (failed.load()) return;  // not started: another test has failed
    try {
      switch (jobs[k].kind) {
        case io::LabTest::kBiaxial:
          results[k] = biaxial(lk, base, jobs[k].pressure, biax_of[k]);
          break;
        case io::LabTest::kUnconfined: {
          Table curve({"step", "time_s", "axial_strain", "lateral_strain", "stress_kPa",
                       "bonds_intact", "broken_tensile", "broken_shear"});
          results[k] = unconfined(lk, base, curve);
          break;
        }
        case io::LabTest::kTension: {
          Table curve({"step", "time_s", "strain", "lateral_strain", "stress_kPa",
                       "bonds_intact", "broken_tensile", "broken_shear"});
          results[k] = tension(lk, base, curve);
          break;
        }
        case io::LabTest::kBrazilian: results[k] = brazilian(lk, base); break;
      }
    } catch (const Cancelled&) {
      // stopped for another test's failure, which is the one reported
    } catch (...) {
      errors[k] = std::current_exception();
      failed.store(true);
    }
  };
  // The tests are independent: with several threads they run side by side, one thread
  // each (the engine's results do not depend on its thread count, so neither do the
  // tests'). Inside an outer parallel region (the calibration's fresh-seed checks) and
  // with one thread they run one after the other, each on all the threads there are.
  const int outer = omp_in_parallel() ? 1 : std::min<int>(static_cast<int>(nj), omp_get_max_threads());
  if (outer > 1) {
    // Longest first, so that the last test to start is a short one: biaxial tests (the
    // higher the pressure the later the peak), then unconfined, Brazilian, tension.
    auto rank = [&](const Job& j) {
      switch (j.kind) {
        case io::LabTest::kBiaxial: return 0;
        case io::LabTest::kUnconfined: return 1;
        case io::LabTest::kBrazilian: return 2;
        case io::LabTest::kTension: return 3;
      }
      return 4;
    };
    std::vector<size_t> order(nj);
    for (size_t k = 0; k < nj; ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      const int ra = rank(jobs[a]), rb = rank(jobs[b]);
      return ra != rb ? ra < rb : jobs[a].pressure > jobs[b].pressure;
    });
    const int levels = omp_get_max_active_levels();
    omp_set_max_active_levels(1);
#pragma omp parallel for num_threads(outer) schedule(dynamic, 1)
    for (size_t m = 0; m < nj; ++m) run_job(order[m]);
    omp_set_max_active_levels(levels);
  } else {
    for (size_t k = 0; k < nj; ++k) {
      run_job(k);
      if (errors[k]) break;
    }
  }
  json tests = json::array();
  std::vector<BiaxialResult> biax;
  for (size_t k = 0; k < nj; ++k) {  // the first failure in the scenario's order
    if (!errors[k]) continue;
    try {
      std::rethrow_exception(errors[k]);
    } catch (const RunError& e) {
      throw RunError(std::string(e.what()) + " Partial results kept in " + dir.path(""));
    }
  }
  for (size_t k = 0; k < nj; ++k) {
    tests.push_back(results[k]);
    for (auto& b : biax_of[k]) biax.push_back(std::move(b));
    for (auto& st : labs[k].stages) lab.stages.push_back(st);
    for (auto& w : labs[k].warnings) lab.warnings.push_back(w);
    lab.total_steps += labs[k].total_steps;
  }
  for (const auto& t : tests)
    if (t["test"] != "biaxial" && !t["has_peak"].get<bool>())
      lab.warn(t["folder"].get<std::string>() +
               ": no peak before the maximum strain: the strength reported is the stress at "
               "the end, a lower bound (raise the test's max_*_strain)");
  for (const auto& t : tests)
    if (t.value("inertial_number", 0.0) > kQuasiStaticInertialNumber)
      lab.warn(t["folder"].get<std::string>() + ": measured inertial number " +
               human(t["inertial_number"].get<double>()) + " above the quasi-static bound " +
               human(kQuasiStaticInertialNumber));
  // top-level macro parameters
  json macro = json::object();
  const json* ucs = nullptr;
  const json* ten = nullptr;
  const json* bra = nullptr;
  for (const auto& t : tests) {
    if (t["test"] == "unconfined") ucs = &t;
    if (t["test"] == "tension") ten = &t;
    if (t["test"] == "brazilian") bra = &t;
  }
  const json* stiff = ucs ? ucs : (tests.empty() || tests[0]["test"] != "biaxial" ? nullptr : &tests[0]);
  if (stiff) {
    for (const char* k : {"young_modulus_MPa", "poisson_ratio", "peak_stress_kPa", "strain_at_peak"})
      macro[k] = (*stiff)[k];
    macro["stiffness_and_peak_from"] = (*stiff)["folder"];
  }
  if (ten) macro["tensile_strength_kPa"] = (*ten)["tensile_strength_kPa"];
  if (bra) {
    macro["brazilian_tensile_strength_kPa"] = (*bra)["tensile_strength_kPa"];
    if (!ten) macro["tensile_strength_kPa"] = (*bra)["tensile_strength_kPa"];
  }
  std::unique_ptr<analysis::MohrCoulombFit> fit;
  if (!biax.empty()) {
    std::vector<analysis::MohrCircle> circles;
    for (const auto& b : biax) circles.push_back({b.s3, b.s1});
    try {
      fit = std::make_unique<analysis::MohrCoulombFit>(analysis::fit_mohr_coulomb(circles));
      macro["friction_angle_deg"] = fit->friction_angle_deg;
      macro["cohesion_kPa"] = fit->cohesion_Pa / 1e3;
      macro["mohr_coulomb_rms_residual_kPa"] = fit->rms_residual_Pa / 1e3;
      macro["mohr_coulomb_circles"] = circles.size();
      if (circles.size() < 3)
        lab.warn("Mohr-Coulomb fit from " + std::to_string(circles.size()) +
                 " circles: give three or more confining pressures for a meaningful fit");
    } catch (const std::invalid_argument& e) {
      lab.warn(std::string("no Mohr-Coulomb fit: ") + e.what());
    }
  }
  json summary = {{"claydem_version", "0.1.0"},
                  {"scenario", sc.file},
                  {"title", sc.title},
                  {"seed", sc.seed},
                  {"threads", omp_get_max_threads()},
                  {"tests_side_by_side", outer}};
  summary["sample"] = {{"material", sc.materials[lab.mat].name},
                       {"count", gen.count},
                       {"porosity", gen.porosity},
                       {"target_porosity", gen.target_porosity},
                       {"d_min_m", gen.d_min},
                       {"d_max_m", gen.d_max},
                       {"d_mean_equivalent_m", lab.d_mean},
                       {"box_m", {g.lo.x, g.lo.y, g.hi.x, g.hi.y}},
                       {"bonds_installed", bonds},
                       {"coordination_number", coordination},
                       {"erdf_steps", gen.steps},
                       {"erdf_wall_time_s", gen.wall_seconds},
                       {"erdf_lowest_mu", gen.lowest_mu},
                       {"state_hash", std::to_string(impl_->base.state_hash())}};
  summary["loading"] = {{"strain_rate_per_s", lab.rate},
                        {"inertial_number_target", L.inertial_number},
                        {"sigma_ref_kPa", sigma_ref / 1e3},
                        {"sigma_ref_is", sigma_ref_is},
                        {"inertial_number_at_sigma_ref", i_est},
                        {"quasi_static_bound", kQuasiStaticInertialNumber},
                        {"local_damping", L.local_damping}};
  for (auto it = macro.begin(); it != macro.end(); ++it) summary[it.key()] = it.value();
  summary["tests"] = tests;
  summary["stages"] = lab.stages;
  summary["warnings"] = lab.warnings;
  summary["steps"] = lab.total_steps;
  // the figures, from the files just written (as `claydem plot` redraws them)
  draw_lab_figures(dir.path(prefix), summary);
  return summary;
}

RunReport run_lab(const io::Scenario& sc, const RunOptions& opt) {
  const auto t_start = Clock::now();
  const Laboratory lab(sc, opt);
  io::OutputDir dir(opt.out_dir);
  io::render_png(lab.sample(), dir.path("sample.png"),
                 (sc.title.empty() ? sc.file : sc.title) + ": prepared sample");
  json summary = lab.run_tests(sc, dir, "");
  const double wall = std::chrono::duration<double>(Clock::now() - t_start).count();
  summary["wall_time_s"] = wall;
  io::write_file_atomic(dir.path("summary.json"), summary.dump(2) + "\n");
  dir.commit();
  if (!opt.quiet) {
    std::printf("\n%s: %s\n", sc.file.c_str(), sc.title.c_str());
    for (const char* k : {"young_modulus_MPa", "poisson_ratio", "peak_stress_kPa",
                          "strain_at_peak", "tensile_strength_kPa",
                          "brazilian_tensile_strength_kPa", "friction_angle_deg", "cohesion_kPa"})
      if (summary.contains(k)) std::printf("  %-34s %s\n", k, summary[k].dump().c_str());
    std::printf("  results in %s (%s s)\n", dir.target().string().c_str(), human(wall).c_str());
  }
  RunReport rep;
  rep.wall_seconds = wall;
  rep.steps = summary["steps"].get<int64_t>();
  rep.summary_path = (dir.target() / "summary.json").string();
  return rep;
}

}  // namespace claydem::lab
