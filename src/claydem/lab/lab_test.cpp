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

}  // namespace claydem::lab::lab_test
