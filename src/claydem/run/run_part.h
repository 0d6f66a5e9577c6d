// claydem::run::RunPart -- an analysis or output plugged into a stage run (run/stage_run.h):
// an observer of the stage loop that also says where it runs in each step, which columns it
// adds to history.csv, what of it a checkpoint keeps, and what it adds to the results
// folder at the end. The stage run knows its parts only through this interface: a scenario's
// analyses (the cap cover's, field/cap_cover.h) come from the RunPartMaker of the run's
// options (field/scenario_run.h gives the one for a scenario's sections).
#pragma once
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "claydem/core/bytes.h"
#include "claydem/io/output_dir.h"
#include "claydem/run/run_history.h"
#include "claydem/run/stage_loop.h"
#include "claydem/scenario/scenario.h"
#include "claydem/step/simulation.h"

namespace claydem::run {

// Where an observer runs in each step, in this order (the order of addition within one
// place): analyses see the step first (before a check may end the stage), then the checks,
// the history, the outputs (VTK frames), and last the run's control (checkpoints, stops).
enum class ObserverOrder : int {
  kAnalysis = 0,
  kCheck = 1,
  kRecord = 2,
  kOutput = 3,
  kControl = 4
};

// What the run's end collects from its parts.
struct RunEnd {
  nlohmann::json& summary;  // summary.json: a part adds its keys and its files ("files")
  std::string report_text;  // printed at the end (report.txt's text)
};

class RunPart : public StageObserver {
 public:
  virtual ObserverOrder order() const { return ObserverOrder::kAnalysis; }
  // Its name, the tag of its state in the run's checkpoint.
  virtual std::string_view name() const = 0;
  // Its columns of history.csv, if any.
  virtual const HistoryColumns* history_columns() const { return nullptr; }
  // Its state in the run's checkpoint; loading copies the files it drew before the
  // checkpoint from that folder (`from_dir`), naming in `missing` those no longer there,
  // and throws core::TruncatedError when the state does not fit the loaded model.
  virtual void save_state(core::ByteWriter&) const {}
  virtual void load_state(core::ByteReader&, const step::Simulation&,
                          const std::string& /*from_dir*/, std::string& /*missing*/) {}
  // Writes what it holds back (pictures taken, not yet drawn): before a checkpoint, whose
  // files must exist, and when the run fails.
  virtual void flush() {}
  // The run's end: its files, summary keys and report.
  virtual void finish(const step::Simulation&, RunEnd&) {}
};

// The parts of a run of `sc` writing into `dir`, made once per run (and again on a resume,
// before their states are loaded).
using RunPartMaker = std::function<std::vector<std::unique_ptr<RunPart>>(
    const scenario::Scenario& sc, const io::OutputDir& dir)>;

}  // namespace claydem::run
