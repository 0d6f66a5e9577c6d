#include "claydem/field/scenario_run.h"

#include "claydem/field/cap_cover.h"
#include "claydem/field/quasi_static.h"
#include "claydem/field/water_load.h"
#include "claydem/lab/laboratory.h"
#include "claydem/report/run_report_part.h"

namespace claydem::field {

run::RunPartMaker scenario_parts() {
  return [](const scenario::Scenario& sc, const io::OutputDir& dir) {
    std::vector<std::unique_ptr<run::RunPart>> parts;
    if (sc.cap_cover.enabled) {
      parts.push_back(std::make_unique<CapCoverReport>(sc.cap_cover, dir));
      parts.push_back(std::make_unique<QuasiStaticWatch>(sc));
    }
    if (sc.water.enabled) parts.push_back(std::make_unique<WaterLoadPart>(sc));
    parts.push_back(std::make_unique<report::RunReportPart>(sc, dir));
    return parts;
  };
}

run::RunReport run_scenario(const scenario::Scenario& sc, const run::RunOptions& opt) {
  return sc.lab.enabled ? lab::run_lab(sc, opt) : run::run_stages(sc, opt, scenario_parts());
}

run::RunReport resume_scenario(const std::string& checkpoint, const run::RunOptions& opt,
                               const run::ScenarioParser& parse) {
  return run::resume_stages(checkpoint, opt, parse, scenario_parts());
}

}  // namespace claydem::field
