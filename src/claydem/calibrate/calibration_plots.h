// claydem::calibrate plots -- the pictures of a calibration or a back-analysis (PNG,
// io::plot_png): the misfit against the evaluation, and each target's figure against each
// free parameter over the evaluations made.
#pragma once
#include <string>
#include <vector>

#include "claydem/calibrate/calibrator.h"

namespace claydem::calibrate {

// log10 of every evaluation's misfit and of the best so far; a failed evaluation has no point.
void draw_convergence(const Result& res, const std::string& title, const std::string& path);

// Target `t`'s figure at every evaluation against each free parameter over its value at
// `best`, the target marked.
void draw_sensitivity(const Result& res, const std::vector<FreeParameter>& free, const Target& t,
                      const std::vector<double>& best, const std::string& title,
                      const std::string& path);

}  // namespace claydem::calibrate
