// claydem::run::run_stages -- runs a stage scenario (its [[stage]] list) and writes its
// results folder:
//   summary.json        headline figures (per stage: steps, time, why it stopped)
//   history.csv         time series: energies and balance error, unbalanced ratio,
//                       contacts, bonds, per wall force / displacement (run/run_history.h)
//   events.csv          every bond failure (step, time, point, particles, mode, forces)
//   particles_final.csv final state of every disc, by stable id
//   final.png           picture of the final state
//   checkpoint.bin      the state at the end of the last stage (run/run_checkpoint.h)
//   with --vtk-every    the VTK series (run/vtk_series.h)
//   and what the run's parts add (run/run_part.h: the cap-cover analysis' figures,
//   report.txt and files, field/cap_cover.h)
// All of it is written into a staging folder renamed onto --out at the end (io::OutputDir).
// Each stage goes through the stage loop (run/stage_loop.h) with the run's observers in
// their order (run/run_part.h's ObserverOrder): the parts' analyses, the sanity checks,
// the history, the VTK series, the checkpoints.
//
// Checkpoints: checkpoint.bin in the staging folder is replaced at the end of every stage,
// every `checkpoint_every` steps and every `checkpoint_minutes` of wall time, so that
// resume_stages() continues the run to the same bits as the run uninterrupted. SIGINT or
// SIGTERM during a run writes a checkpoint, closes history.csv and events.csv, and throws
// Interrupted: the staging folder keeps what was written, and the message says how to
// continue.
#pragma once
#include <string>

#include "claydem/run/run_checkpoint.h"
#include "claydem/run/run_part.h"
#include "claydem/run/run_types.h"
#include "claydem/scenario/scenario.h"

namespace claydem::run {

// `parts`: the run's analyses and outputs beyond the generic ones (field/scenario_run.h's
// scenario_parts for a scenario's own).
RunReport run_stages(const scenario::Scenario& sc, const RunOptions& opt,
                     const RunPartMaker& parts = {});
// Continues the run saved in `checkpoint` (refused with io::CheckpointError when the file
// is damaged or of another version), its scenario parsed again by `parse`. The partial
// folder it came from is removed once the resumed run has committed its results, or
// written its own checkpoint when it stops.
RunReport resume_stages(const std::string& checkpoint, const RunOptions& opt,
                        const ScenarioParser& parse, const RunPartMaker& parts = {});

}  // namespace claydem::run
