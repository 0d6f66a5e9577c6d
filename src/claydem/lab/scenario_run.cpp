#include "claydem/lab/scenario_run.h"

#include "claydem/lab/cap_cover.h"
#include "claydem/lab/laboratory.h"

namespace claydem::lab {

RunPartMaker scenario_parts() {
  return [](const spec::Scenario& sc, const io::OutputDir& dir) {
    std::vector<std::unique_ptr<RunPart>> parts;
    if (sc.cap_cover.enabled) parts.push_back(std::make_unique<CapCoverReport>(sc.cap_cover, dir));
    return parts;
  };
}

RunReport run_scenario(const spec::Scenario& sc, const RunOptions& opt) {
  return sc.lab.enabled ? run_lab(sc, opt) : run_stages(sc, opt, scenario_parts());
}

RunReport resume_scenario(const std::string& checkpoint, const RunOptions& opt,
                          const ScenarioParser& parse) {
  return resume_stages(checkpoint, opt, parse, scenario_parts());
}

}  // namespace claydem::lab
