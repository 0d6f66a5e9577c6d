// claydem::run stage loop -- the one loop every stage of every run goes through: the
// command's stage runs (run/stage_run.h), the laboratory's tests (lab/lab_test.h) and the
// Python module's Model.run_stage.
//
//   begin:  the caller sets the stage up (begin_stage() for a scenario's [[stage]]: damping,
//           wall controls, timestep, bonds; a lab test sets its own walls), then
//   loop:   observers' before_step -> Simulation::step() -> observers' after_step (any may
//           end the stage with a reason) -> the stop rule -> the progress line ->
//           observers' going_on (outputs, checkpoints, interruptions) -> next step
//   end:    observers' stage_ends (final checks and rows), the "done" line, a StageRecord.
//
// An observer is a small object of one interface (StageObserver) plugged into the loop: the
// history rows, the sanity and energy checks, the cap-cover analysis, VTK frames,
// checkpoints, a Python callback. Observers run in the order they were added; none of them
// is called per contact, so a virtual call per step and observer costs nothing measurable.
// The loop itself moves no bit: the physics is Simulation::step() and what the observers'
// before_step hooks (controllers) set.
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "claydem/scenario/scenario.h"
#include "claydem/step/simulation.h"

namespace claydem::run {

// The running stage as its observers see it.
class StageView {
 public:
  StageView(step::Simulation& sim, const std::string& name, int64_t step0, double t0)
      : sim(sim), name(name), step0(step0), t0(t0) {}
  step::Simulation& sim;
  const std::string& name;
  const int64_t step0;  // step count at the stage's start
  const double t0;      // time at the stage's start, s
  int64_t n = 0;        // steps of the stage done (after the step)
  // This step's energies (Simulation::energies()), computed once for every observer.
  const step::Energies& energies() {
    if (energies_step_ != sim.step_count) {
      energies_ = sim.energies();
      energies_step_ = sim.step_count;
    }
    return energies_;
  }

 private:
  step::Energies energies_{};
  int64_t energies_step_ = -1;
};

// Why a stage ended: a scenario stage's criteria, or a reason of the caller's own (an
// observer's, a lab test's peak, a Python callback), as summary.json's stop_reason names it.
enum class StopKind : uint8_t { kNone, kUnbalancedRatio, kMaxSteps, kMaxTime, kCustom };
struct StopReason {
  StopKind kind = StopKind::kNone;
  std::string text;  // "unbalanced_ratio", "max_steps", "max_time", or the observer's words
  StopReason() = default;
  StopReason(StopKind k);  // NOLINT(google-explicit-constructor): a criterion is its reason
  static StopReason custom(std::string why) {
    StopReason r;
    r.kind = StopKind::kCustom;
    r.text = std::move(why);
    return r;
  }
  explicit operator bool() const { return kind != StopKind::kNone; }
  bool operator==(StopKind k) const { return kind == k; }
};

class StageObserver {
 public:
  virtual ~StageObserver() = default;
  // The stage's start actions are done; its first step is next.
  virtual void stage_begins(StageView&) {}
  // Before each step: controllers that steer walls or particles.
  virtual void before_step(StageView&) {}
  // After each step: a non-empty reason ends the stage (StopKind::kCustom; the later
  // observers and the stop rule are not asked then).
  virtual std::string after_step(StageView&) { return {}; }
  // After each step that does not end the stage: outputs, checkpoints, interruptions.
  virtual void going_on(StageView&) {}
  // Words for the progress line (a cover's base movement); "" for none.
  virtual std::string progress(const StageView&) const { return {}; }
  // The stage has ended, for `reason`.
  virtual void stage_ends(StageView&, const StopReason& /*reason*/) {}
};

// What a stage did: the entry of summary.json's "stages".
struct StageRecord {
  std::string name;
  StopReason stop;
  int64_t steps = 0;
  double simulated_time_s = 0.0, wall_time_s = 0.0, timestep_s = 0.0, unbalanced_ratio = 0.0;
  std::optional<int64_t> bonds_installed;  // a scenario stage's bonds installed at its start
  nlohmann::json to_json() const;
};

// A controller as an observer: `fn(sim)` before each step (a lab test's servo targets).
class BeforeEachStep : public StageObserver {
 public:
  explicit BeforeEachStep(std::function<void(step::Simulation&)> fn) : fn_(std::move(fn)) {}
  void before_step(StageView& v) override { fn_(v.sim); }

 private:
  std::function<void(step::Simulation&)> fn_;
};

// The stop rule of a stage: why it is over after its n-th step (StopKind::kNone to go on).
using StopRule = std::function<StopReason(const step::Simulation&, int64_t n)>;

class StageLoop {
 public:
  // `where` prefixes the messages of a blow-up (the scenario file).
  StageLoop(step::Simulation& sim, std::string name, std::string where, bool quiet)
      : sim_(sim), name_(std::move(name)), where_(std::move(where)), quiet_(quiet) {}
  StageLoop& observe(StageObserver& o) {
    observers_.push_back(&o);
    return *this;
  }
  StageLoop& stop_when(StopRule rule) {
    stop_ = std::move(rule);
    return *this;
  }
  // The stage's budget, for its progress line (run/stage_progress.h): max_steps and
  // max_time_s (0: none), and whether a balance rule can end it earlier.
  StageLoop& budget(int64_t max_steps, double max_time_s, bool may_stop_early) {
    max_steps_ = max_steps;
    max_time_ = max_time_s;
    early_ = may_stop_early;
    return *this;
  }
  // Runs the stage from now (its start actions just done) to its end. Throws RunError on a
  // blow-up, and whatever an observer throws (an interruption).
  StageRecord run() { return go(sim_.step_count, sim_.time, 0.0, false); }
  // Continues a stage that started at step0 / t0 in an earlier part of a run (a resumed
  // checkpoint; `wall_before`: its wall seconds then): observers get no stage_begins.
  StageRecord resume(int64_t step0, double t0, double wall_before) {
    return go(step0, t0, wall_before, true);
  }
  // Wall seconds of the stage so far (with wall_before), while it runs and after.
  double wall_seconds() const;

 private:
  StageRecord go(int64_t step0, double t0, double wall_before, bool resumed);

  step::Simulation& sim_;
  std::string name_, where_;
  bool quiet_;
  std::vector<StageObserver*> observers_;
  StopRule stop_;
  int64_t max_steps_ = 0;
  double max_time_ = 0.0;
  bool early_ = false;
  double wall_before_ = 0.0;
  std::chrono::steady_clock::time_point wall0_ = std::chrono::steady_clock::now();
};

// A scenario's [[stage]]: its start actions (local damping, wall controls, the timestep
// from the scenario, bonds; returns the bonds installed; `bond_energy`, when given, gets
// the strain energy of the bonds installed across a gap) ...
int64_t begin_stage(const scenario::Scenario& sc, const scenario::StageSpec& st,
                    step::Simulation& sim, double* bond_energy = nullptr);
// ... and its stop criteria as a StopRule: the unbalanced ratio (checked every check_every
// steps after min_steps), max_steps, max_time (from t0, the stage's start).
StopReason stage_stop(const scenario::StageSpec& st, const step::Simulation& sim, int64_t n,
                      double t0);
StopRule stage_stop_rule(const scenario::StageSpec& st, double t0);

}  // namespace claydem::run
