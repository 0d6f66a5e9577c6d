// claydem::lab scenario run -- a scenario run as its sections ask: a [lab] series
// (lab/laboratory.h), or its stages (lab/stage_run.h) with the analyses its sections call
// for as the run's parts (lab/run_part.h): the cap-cover analysis (lab/cap_cover.h) where
// it has [cap_cover] (or a [cover], which sets it up). The command, the Python module,
// studies and back-analyses all run scenarios through here.
#pragma once
#include <string>

#include "claydem/lab/run_part.h"
#include "claydem/lab/run_types.h"
#include "claydem/lab/stage_run.h"
#include "claydem/spec/scenario.h"

namespace claydem::lab {

// The parts of a stage run of a scenario: one per analysis its sections ask for.
RunPartMaker scenario_parts();
RunReport run_scenario(const spec::Scenario& sc, const RunOptions& opt);
// Continues a stage run from its checkpoint (lab/stage_run.h's resume_stages).
RunReport resume_scenario(const std::string& checkpoint, const RunOptions& opt,
                          const ScenarioParser& parse);

}  // namespace claydem::lab
