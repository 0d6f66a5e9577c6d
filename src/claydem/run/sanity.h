// claydem::run sanity checks -- a run that has blown up stops with a message naming the step
// and the likely cause, before a non-finite number reaches an output:
//   check_sane   non-finite positions or energies, an overlap beyond half the smaller
//                radius (springs too soft for the load), a particle thrown out of the
//                model's region;
//   SanityWatch  the observer that runs it during a stage (every `every` steps or
//                `every2` steps, and at the stage's end), its message naming the stage.
#pragma once
#include <cstdint>
#include <string>

#include "claydem/run/stage_loop.h"
#include "claydem/step/simulation.h"

namespace claydem::run {

// The model's region: the particles' bounding box at the start, grown by ten times its
// size. A particle beyond it has been thrown out of the model.
struct Region {
  double x0, y0, x1, y1;
};
Region model_region(const step::Simulation& s);

// Throws RunError when the state is no longer physical; `where` (the scenario file) starts
// the message, `e` are the step's energies.
void check_sane(const step::Simulation& s, const std::string& where, double stable_dt,
                const Region& region, const step::Energies& e);

class SanityWatch : public StageObserver {
 public:
  SanityWatch(std::string where, const Region& region, double stable_dt, int64_t every,
              int64_t every2)
      : where_(std::move(where)),
        region_(region),
        stable_dt_(stable_dt),
        every_(every),
        every2_(every2) {}
  std::string after_step(StageView& v) override {
    if (v.n % every_ == 0 || v.n % every2_ == 0) check(v);
    return {};
  }
  void stage_ends(StageView& v, const StopReason&) override { check(v); }

 private:
  void check(StageView& v) const;
  std::string where_;
  Region region_;
  double stable_dt_;
  int64_t every_, every2_;
};

}  // namespace claydem::run
