// claydem::lab::run_scenario -- runs a scenario's stages and writes its results folder:
//   summary.json        headline figures (per stage: steps, time, why it stopped)
//   history.csv         time series: energies and balance error, unbalanced ratio,
//                       contacts, bonds, per wall force / displacement
//   events.csv          every bond failure (step, time, point, particles, mode, forces)
//   particles_final.csv final state of every disc, by stable id
//   final.png           picture of the final state
// All of it is written into a staging folder renamed onto --out at the end (io::OutputDir).
#pragma once
#include <functional>
#include <string>

#include "claydem/io/scenario.h"
#include "claydem/step/simulation.h"

namespace claydem::lab {

struct RunOptions {
  std::string out_dir = "results/demo";
  int threads = 0;      // 0: OpenMP default
  bool quiet = false;   // no progress line
};

// A run that cannot go on (blow-up): a message naming the step and the likely cause.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunReport {
  double wall_seconds = 0.0;
  int64_t steps = 0;
  std::string summary_path;
};

RunReport run_scenario(const io::Scenario& sc, const RunOptions& opt);

}  // namespace claydem::lab
