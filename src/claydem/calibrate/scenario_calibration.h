// claydem::calibrate::run_scenario_calibration -- `claydem calibrate TARGETS.toml` on a stage
// scenario ([[stage]] list or [cover]): a back-analysis (docs/calibration.md, "Back-analysis
// of a stage scenario"). run_calibration (run_calibration.h) hands a spec with stage = true
// here.
//
// The free parameters are --set addresses of numbers, the targets summary.json keys (dotted
// paths). Each evaluation reads the scenario once per seed with the file's `set` overrides,
// then `address=value` of each free parameter (io/override_text.h), runs it
// (run::run_stages, quiet) into OUT/evaluations/eval_NNN/seed_S/, and returns for each
// target the mean over the seeds whose summary holds a number there. An evaluation is
// Infeasible (calibrator.h: recorded as failed, searched away from) when a run of it fails
// (run::RunError, or an InputError of its generation) or no seed gives a target's number.
// The search is the calibrator's: no structure phase (no proportionality is known), BOBYQA
// (COBYLA for one parameter) in the logarithms of the parameters (lo > 0) from `start`.
// Seeds of one evaluation run side by side: seed k on MPI rank k mod N (distributed.h;
// rank 0 runs the search, the others wait for evaluations; the ranks write into the same
// folder, a shared file system) and, within a rank, on its OpenMP threads, each run's engine
// on one thread. The engine gives the same bits on any thread count, so every output is
// the same for any threads and ranks.
// Outputs (OUT): evaluations.csv (evaluation, phase, each free parameter, each target's
// mean, objective; written as made, --resume reads it), evaluations_seeds.csv (every seed's
// figures and error), summary.json, report.txt, convergence.png, sensitivity_<target>.png,
// best_overrides.txt (the best point as KEY=VALUE lines: the sets, then the free values),
// best/seed_S/ (copies of the best evaluation's run folders).
#pragma once
#include "claydem/calibrate/run_calibration.h"

namespace claydem::calibrate {

run::RunReport run_scenario_calibration(const scenario::CalibrationSpec& spec,
                                        const CalibrationOptions& opt);

}  // namespace claydem::calibrate
