// claydem::field scenario run -- a scenario run as its sections ask: a [lab] series
// (lab/laboratory.h), or its stages (run/stage_run.h) with the analyses its sections call
// for as the run's parts (run/run_part.h): the cap-cover analysis (field/cap_cover.h) where
// it has [cap_cover] (or a [cover], which sets it up). The command, the Python module,
// studies and back-analyses all run scenarios through here.
#pragma once
#include <string>

#include "claydem/run/run_part.h"
#include "claydem/run/run_types.h"
#include "claydem/run/stage_run.h"
#include "claydem/scenario/scenario.h"

namespace claydem::field {

// The parts of a stage run of a scenario: one per analysis its sections ask for.
run::RunPartMaker scenario_parts();
run::RunReport run_scenario(const scenario::Scenario& sc, const run::RunOptions& opt);
// Continues a stage run from its checkpoint (run/stage_run.h's run::resume_stages).
run::RunReport resume_scenario(const std::string& checkpoint, const run::RunOptions& opt,
                               const run::ScenarioParser& parse);

}  // namespace claydem::field
