// claydem::study::estimated_work: how long a study's run will take, relative to the others;
// time_left: how long the study has left.
#pragma once

#include <vector>

#include "claydem/scenario/scenario.h"

namespace claydem::study {

// A run's work in particle-steps up to a constant, for the study's time left: for a cover,
// its discs (a two-disc cluster counts two) times its movement's duration (movement / speed
// plus the ramp) over its smallest layer's mean grain diameter (the stable timestep goes as
// the grain size: steps as duration / D). Half the grain size is 8 times the work, twice the
// layer's thickness twice. Any other scenario: 1 (runs of equal cost). The settle stage and
// the generation, which the same grid's runs share in proportion, are left out.
double estimated_work(const scenario::Scenario& sc);

// The state of a study's run for its time left: its estimated work, and how long it has been
// running (< 0: not started; a run that ended is left out).
struct RunClock {
  double work = 1.0;
  double elapsed_s = -1.0;
};

// The wall time a study has left, at `pace` (seconds per unit of work, the runs that ran: their
// wall times over their work): each run still to come its work times the pace, each run under
// way that less the time it has run (not below 0), the sum shared by the runs under way (at
// least one) side by side.
double time_left(const std::vector<RunClock>& runs, double pace);

}  // namespace claydem::study
