// claydem::calibrate::run_calibration -- `claydem calibrate TARGETS.toml`: the calibrator
// (calibrator.h) wired to the virtual laboratory (lab/laboratory.h).
//
// One sample is generated and prepared from the targets file's [lab] scenario (or one per
// [calibration] seed: the figures are then their means); every evaluation runs the
// scenario's tests on a copy of it with the candidate micro parameters (so the noise is
// the model's, not the packing's). Structure first: E is
// proportional to kn at fixed ks/kn, the tensile strength to a_n (the paper's section
// 3.2, measured in docs/validation.md); then NLopt's BOBYQA on the remaining misfit.
// At the end the calibrated parameters are checked on fresh samples (check_seeds, run in
// parallel on the available threads), mean and spread reported per target.
// Outputs (DIR): evaluations.csv (every evaluation, written as it is made: an interrupted
// calibration resumes from it with --resume), calibrated.toml (material and pair blocks
// ready for a scenario), summary.json, report.txt, convergence.png, sensitivity_<target>.png,
// evaluations/eval_NNN/ (eval_NNN/seed_S/ with several samples, whose figures are also in
// evaluations_seeds.csv) and check_seed_S/ (the lab tests' own folders).
#pragma once
#include <string>

#include <vector>

#include "claydem/calibrate/calibrator.h"
#include "claydem/run/run_types.h"
#include "claydem/scenario/scenario.h"

namespace claydem::calibrate {

struct CalibrationOptions {
  std::string out_dir = "results/calibration";
  int threads = 0;
  bool quiet = false;
  std::string resume;  // evaluations.csv of an earlier run of the same file
};

// The targets of a [lab] calibration with the structure the calibrator exploits: E
// proportional to kn (ks following at its ratio), the tensile strengths to a_n, tan(phi)
// to mu; and the targets the calibrated pair's active terms steer (contact/law_term.h's
// SteeredTarget), unless another target claims their parameter.
std::vector<Target> lab_targets(const scenario::CalibrationSpec& spec);

run::RunReport run_calibration(const scenario::CalibrationSpec& spec,
                               const CalibrationOptions& opt);

}  // namespace claydem::calibrate
