// claydem::run::StageProgress -- how far a running stage is and how long it has left, on
// stderr. On a terminal one line overwritten in place, at most once a second; on a pipe or
// a file (a saved log) a plain line each time the stage is another 5 % done (every 30 s of
// wall time where its length is not known), so that no line grows without end.
//
// The line: the stage, its step, the simulated time, the fraction done of its budget
// (max_steps, max_time_s: whichever is nearer its end; a stage that can stop earlier on
// its balance says "at most"), the time left at this pace, particle-steps/s, broken bonds,
// and what the observers add (a cover's base movement).
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

#include "claydem/step/simulation.h"

namespace claydem::run {

// stderr is a terminal (progress overwritten in place) rather than a pipe or a file.
bool progress_on_terminal();
// A time left as people read it: "45 s", "12 min", "2.5 h".
std::string duration_text(double seconds);

class StageProgress {
 public:
  using Clock = std::chrono::steady_clock;
  // budget: the stage's max_steps and max_time_s (0: none); may_stop_early: a balance rule
  // can end it before the budget; n_start, t_start: its steps and simulated time when this
  // part of the run began (0 unless resumed), at `start`
  StageProgress(std::string stage, int64_t max_steps, double max_time_s, bool may_stop_early,
                int64_t n_start, double t_start, Clock::time_point start);
  // The fraction of the budget done after n steps and t s of simulated time (-1: unknown).
  double fraction(int64_t n, double t) const;
  // Called every few steps: prints when it is time to (see above). n_part: the steps of this
  // part of the run (particle-steps/s), extra: the observers' words.
  void update(int64_t n, int64_t n_part, double t, const step::Simulation& sim,
              const std::string& extra);
  // The stage's last line.
  void done(int64_t steps, double simulated_s, double wall_s, const std::string& reason);
  // The text of a progress line (without its end), for the tests.
  std::string text(int64_t n, int64_t n_part, double t, double elapsed_s, size_t particles,
                   int64_t broken, const std::string& extra) const;

 private:
  std::string stage_;
  int64_t max_steps_;
  double max_time_;
  bool early_;
  double f_start_;
  Clock::time_point start_, last_;
  bool terminal_;
  int printed_step_ = -1;  // the last 5 % step printed on a pipe
};

}  // namespace claydem::run
