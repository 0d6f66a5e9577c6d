// claydem::report figures -- the standard x-y figures of a results folder, drawn from its
// files only (summary.json and the CSV files next to it). A run draws them this way at its
// end, and `claydem plot DIR` redraws them, so the two cannot differ.
//   laboratory: per test stress_strain.png; biaxial_curves.png (Figure 4),
//               biaxial_volumetric.png, mohr.png (Figure 5), compression_tension.png (Figure 6)
//   cap cover:  load_displacement.png (Figure 7) from load_curve.csv
//   stage run:  final.png again from checkpoint.bin (the final state), when it is there
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "claydem/step/simulation.h"

namespace claydem::report {

// The lab figures of `folder`, whose summary is `summary` (tests' history.csv in their
// folders). Returns the files drawn (relative to `folder`).
std::vector<std::string> draw_lab_figures(const std::string& folder, const nlohmann::json& summary);
// load_displacement.png from `folder`/load_curve.csv and the cap-cover figures of `summary`.
std::vector<std::string> draw_cap_cover_figures(const std::string& folder,
                                                const nlohmann::json& summary);
// What summary.json of `folder` says it is: lab, cap cover, stage run. Throws
// scenario::InputError when `folder` has no readable summary.json, std::runtime_error naming
// the file when a CSV it needs is missing.
std::vector<std::string> redraw(const std::string& folder);
// final.png's title: `title`, then where a moving base ended and the load on it (from
// `summary`), else the simulated time; the broken bonds.
std::string final_picture_title(const std::string& title, const step::Simulation& sim,
                                const nlohmann::json& summary);

}  // namespace claydem::report
