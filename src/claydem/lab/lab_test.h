// claydem::lab::lab_test -- the pieces of the virtual laboratory's tests (lab/laboratory.h):
// the state shared by the tests of one series (Lab: the sample's figures, the loading rate,
// the outputs, the stage records and warnings), the recorded curve of a test (Table), the
// wall controls, the peak watch that ends a loading stage past its peak, and the four
// tests themselves (one file each, listed in lab/lab_test_runs.cpp), each on its own copy
// of the prepared sample.
#pragma once
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "claydem/io/output_dir.h"
#include "claydem/io/render_png.h"
#include "claydem/io/results_csv.h"
#include "claydem/io/table.h"
#include "claydem/run/build.h"
#include "claydem/run/run_types.h"
#include "claydem/run/sanity.h"
#include "claydem/run/stage_loop.h"
#include "claydem/scenario/scenario.h"
#include "claydem/step/simulation.h"

namespace claydem::lab::lab_test {

using Clock = std::chrono::steady_clock;
using core::Vec2;
using nlohmann::json;

enum WallIndex { kBottom = 0, kTop = 1, kLeft = 2, kRight = 3 };

// Normal force the particles exert on a wall (positive when they push on it), N/m.
inline double push(const core::Wall& w) {
  return -dot(w.force, w.normal);
}

inline void set_servo(core::Wall& w, double target_N, double vmax) {
  w.control = core::WallControl::kServo;
  w.servo_target_N = target_N;
  w.servo_max_speed = vmax;
  w.servo_gain_factor = 0.5;
}

inline void set_velocity(core::Wall& w, Vec2 v) {
  w.control = core::WallControl::kVelocity;
  w.ramp_duration = 0.0;
  w.velocity = v;
}

// From rest to v linearly over `ramp` seconds from time t0 (a loading platen's start).
inline void set_velocity_ramped(core::Wall& w, Vec2 v, double t0, double ramp) {
  w.control = core::WallControl::kVelocity;
  w.velocity = {0.0, 0.0};
  w.ramp_from = {0.0, 0.0};
  w.ramp_to = v;
  w.ramp_t0 = t0;
  w.ramp_duration = ramp;
}

// A test's recorded curve: named columns of numbers, one row per record.
using Table = io::Table;

using io::scaled;

// Thrown by a test stopped because another test of its series failed.
struct Cancelled {};

// State shared by the tests of one run.
struct Lab {
  const scenario::Scenario& sc;
  const scenario::LabSpec& L;
  const run::RunOptions& opt;
  io::OutputDir* dir = nullptr;  // outputs go to dir / prefix
  std::string prefix;
  int32_t mat = 0;
  double rho = 0.0;
  double d_mean = 0.0, d_max = 0.0;  // equivalent body diameters (disc, or cluster area)
  double rate = 0.0;                 // strain rate, 1/s
  double wave_speed = 0.0;           // sqrt(contact kn / rho), m/s
  Vec2 lo, hi;                       // sample box
  run::Region region{};
  json stages = json::array();
  json warnings = json::array();
  int64_t total_steps = 0;
  Clock::time_point last_progress = Clock::now();
  // Set when another test of a series running side by side has failed: this one stops
  // at its next check (no point finishing a series whose result is an error).
  const std::atomic<bool>* cancel = nullptr;

  Lab(const scenario::Scenario& s, const run::RunOptions& o) : sc(s), L(s.lab), opt(o) {}

  std::string path(const std::string& name) const { return dir->path(prefix + name); }

  void warn(const std::string& w) {
    warnings.push_back(w);
    std::fprintf(stderr, "claydem: warning: %s\n", w.c_str());  // even with --quiet
  }

  bool bonded(const step::Simulation& sim) const { return sim.law(mat, mat).bondable(); }

  // Runs a stage of a test through the stage loop until stop(sim, n) gives a reason (or
  // max_steps); before(sim) runs before each step (controllers). Logs it in `stages`.
  run::StopReason run_stage(step::Simulation& sim, const std::string& name, int64_t max_steps,
                            const std::function<void(step::Simulation&)>& before,
                            const run::StopRule& stop);

  // Steps the loading stage is expected to take, and the record interval for ~rows rows.
  int64_t record_every(const step::Simulation& sim, double max_strain) const {
    const double dt = run::scenario_timestep(sc, sim);
    const double steps = max_strain / (rate * dt);
    return std::max<int64_t>(1, static_cast<int64_t>(steps / static_cast<double>(L.rows)));
  }
  int64_t max_loading_steps(const step::Simulation& sim, double max_strain) const {
    const double dt = run::scenario_timestep(sc, sim);
    return static_cast<int64_t>(1.5 * max_strain / (rate * dt)) + 1000;
  }

  // A relaxation is done when the unbalanced-force ratio is below 1e-3 (checked every
  // 100 steps, after 200) and `extra` holds.
  run::StopRule settled(std::function<bool(const step::Simulation&)> extra) const {
    return [extra](const step::Simulation& s, int64_t n) -> run::StopReason {
      if (n < 200 || n % 100 != 0) return {};
      if (!extra(s)) return {};
      if (s.unbalanced_ratio() < 1e-3) return run::StopKind::kUnbalancedRatio;
      return {};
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
      return fraction > 0.0 && strain > min_strain && strain > 1.2 * strain_peak && peak > s0 &&
             stress - s0 < fraction * (peak - s0) &&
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
    io::write_events(sim, path(f + "/events.csv"));
    io::render_png(
        sim, path(f + "/final.png"),
        title + "  (" + std::to_string(sim.broken_tensile + sim.broken_shear) + " broken bonds)");
  }
};

struct BiaxialResult {
  double pressure, s1, s3;
  Table table;
};

// A test, run on a copy of `base` (the prepared sample), its figures as JSON: at the
// confining pressure P (Pa) for a kind run once per pressure, adding its Mohr circle to
// `circles` if it has one. Each test is one file (lab/biaxial.cpp, lab/unconfined.cpp,
// lab/direct_tension.cpp, lab/brazilian.cpp).
using TestRun = json (*)(Lab& lab, const step::Simulation& base, double P,
                         std::vector<BiaxialResult>& circles);
json biaxial(Lab& lab, const step::Simulation& base, double P, std::vector<BiaxialResult>& all);
json unconfined(Lab& lab, const step::Simulation& base, double, std::vector<BiaxialResult>&);
json tension(Lab& lab, const step::Simulation& base, double, std::vector<BiaxialResult>&);
json brazilian(Lab& lab, const step::Simulation& base, double, std::vector<BiaxialResult>&);

// How each kind of test runs (scenario/lab_test_kinds.h declares what each is): one line
// per test in lab/lab_test_runs.cpp.
struct LabTestRun {
  scenario::LabTest test;
  TestRun run;
};
std::span<const LabTestRun> lab_test_runs();
// The run of a kind (a kind without one is a programming error: std::logic_error).
TestRun lab_test_run(scenario::LabTest test);

}  // namespace claydem::lab::lab_test
