// claydem.Model: a built scenario stepped from Python, stage by stage, with the command's
// observers that move the model or check it (the [water] loading, the sanity watch, the
// energy balance's blow-up check) and Python's own hook; Model.step(n) steps with none.
#pragma once
#include <memory>
#include <optional>
#include <string>

#include "bindings.h"
#include "claydem/field/water_load.h"
#include "claydem/run/build.h"
#include "claydem/run/run_history.h"
#include "claydem/run/sanity.h"
#include "claydem/run/stage_loop.h"
#include "claydem/scenario/scenario.h"
#include "claydem/step/simulation.h"

namespace claydem::python {

class Model {
 public:
  explicit Model(scenario::Scenario sc, bool quiet) : sc_(std::move(sc)), quiet_(quiet) {
    if (sc_.lab.enabled)
      throw std::invalid_argument(sc_.file +
                                  ": a [lab] scenario runs with claydem.run(), not as a Model");
    sim_ = run::build_simulation(sc_, quiet);
    region_ = run::model_region(sim_);
  }

  step::Simulation& sim() { return sim_; }
  const scenario::Scenario& scenario() const { return sc_; }

  int stage_index(const py::object& stage) const {
    if (py::isinstance<py::int_>(stage)) {
      const int k = stage.cast<int>();
      if (k < 0 || static_cast<size_t>(k) >= sc_.stages.size())
        throw py::index_error("stage " + std::to_string(k) + " of " +
                              std::to_string(sc_.stages.size()));
      return k;
    }
    const std::string name = stage.cast<std::string>();
    for (size_t k = 0; k < sc_.stages.size(); ++k)
      if (sc_.stages[k].name == name) return static_cast<int>(k);
    throw py::key_error("no stage '" + name + "' in " + sc_.file);
  }

  // The stage's start actions (damping, wall controls, timestep, bonds).
  int64_t start_stage(const py::object& stage) {
    current_ = stage_index(stage);
    step0_ = sim_.step_count;
    t0_ = sim_.time;
    double installed = 0.0;
    const int64_t bonds = run::begin_stage(sc_, sc_.stages[current_], sim_, &installed);
    history_.bonds_installed(installed);
    return bonds;
  }

  void step(int64_t n) {
    if (sim_.settings.dt <= 0.0) sim_.settings.dt = run::scenario_timestep(sc_, sim_);
    py::gil_scoped_release release;
    for (int64_t k = 0; k < n; ++k) sim_.step();
  }

  // Runs the stage to its stop criterion; returns why it stopped. `callback(model, n)`,
  // if given, is called every `every` steps (a custom controller or a recorder).
  std::string run_stage(const py::object& stage, const py::object& callback, int64_t every,
                        const py::object& self) {
    start_stage(stage);
    const scenario::StageSpec& st = sc_.stages[current_];
    // The Python side of the stage loop: the callback every `every` steps (it stops the
    // stage by returning True) and Ctrl-C, each with the GIL taken for the call only.
    struct PythonHooks : run::StageObserver {
      const py::object& callback;
      const py::object& self;
      int64_t every;
      PythonHooks(const py::object& c, const py::object& s, int64_t e)
          : callback(c), self(s), every(e) {}
      std::string after_step(run::StageView& v) override {
        if (callback.is_none() || every <= 0 || v.n % every != 0) return {};
        py::gil_scoped_acquire gil;
        const py::object r = callback(self, v.n);
        return !r.is_none() && r.cast<bool>() ? "callback" : "";
      }
      void going_on(run::StageView& v) override {
        if ((v.n & 15) != 0) return;
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      }
    } hooks(callback, self, every);
    const double stable_dt = sim_.estimate_timestep(1.0);
    run::SanityWatch sanity(sc_.file, region_, stable_dt, st.history_every, st.check_every);
    // the energy balance's blow-up check, as the command's runs have it (no history.csv)
    history_.set_stage(st.history_every, st.check_every, stable_dt);
    run::StageLoop loop(sim_, st.name, sc_.file, quiet_);
    // the scenario's controllers first, as the command's run parts ([water]: the cracks'
    // pressures), then the checks and Python's hooks
    if (water_) loop.observe(*water_);
    loop.observe(sanity).observe(history_).observe(hooks).stop_when(run::stage_stop_rule(st, t0_));
    loop.budget(st.max_steps, st.max_time, st.stop_unbalanced_ratio > 0.0);
    py::gil_scoped_release release;
    return loop.run().stop.text;
  }

 private:
  scenario::Scenario sc_;
  bool quiet_ = true;
  step::Simulation sim_;
  run::Region region_{};
  run::History history_{sc_.file, {}};
  // [water]: the part that loads the barrier's cracks (field/water_load.h), as in a command run
  std::unique_ptr<field::WaterLoadPart> water_ =
      sc_.water.enabled ? std::make_unique<field::WaterLoadPart>(sc_) : nullptr;
  int current_ = -1;
  int64_t step0_ = 0;
  double t0_ = 0.0;
};

}  // namespace claydem::python
