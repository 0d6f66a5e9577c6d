// claydem::run::run_summary -- summary.json of a stage run: the version, the scenario and
// its overrides, threads, particle and step counts, wall time and speed, the run's parts,
// contacts and bonds, the energies and the balance error, the walls, the sample
// generations, the stages, the final state hash and the files written. The analyses add
// their own keys to it (field/cap_cover.h).
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "claydem/run/run_history.h"
#include "claydem/scenario/scenario.h"
#include "claydem/step/simulation.h"

namespace claydem::run {

struct RunFacts {
  const scenario::Scenario& sc;
  const step::Simulation& sim;
  double wall_seconds;
  int64_t steps;             // stage steps of the whole run
  int parts;                 // 1 + number of resumes
  std::string resumed_from;  // the checkpoint this part continued ("" for none)
  const Balance& balance;
};

nlohmann::json run_summary(const RunFacts& f, const nlohmann::json& stages);

}  // namespace claydem::run
