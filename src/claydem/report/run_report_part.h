// claydem::report::RunReportPart -- the pictures and the report of a stage run's results
// folder, as the last part of the run (run/run_part.h, run::ObserverOrder::kOutput): final.png
// (the final state, titled with where the base ended and the load on it), scenario.toml
// (the scenario as run) and report.html (report/report_html.h), written once every other
// part has added its figures and files.
#pragma once
#include <string_view>

#include "claydem/io/output_dir.h"
#include "claydem/run/run_part.h"
#include "claydem/scenario/scenario.h"

namespace claydem::report {

class RunReportPart : public run::RunPart {
 public:
  RunReportPart(const scenario::Scenario& sc, const io::OutputDir& dir) : sc_(sc), dir_(dir) {}
  run::ObserverOrder order() const override { return run::ObserverOrder::kOutput; }
  std::string_view name() const override { return "report"; }
  void finish(const step::Simulation& sim, run::RunEnd& end) override;

 private:
  const scenario::Scenario& sc_;
  const io::OutputDir& dir_;
};

}  // namespace claydem::report
