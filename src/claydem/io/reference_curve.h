// claydem::io reference curve -- a measured or published load-displacement curve that the
// cap cover's load figure draws beside claydem's (`reference_curves` in [cap_cover]).
// A CSV file: a header line, then one row per point, the displacement of the base (m) in
// the first column and the load on it (kN/m2) in the second; further columns are ignored;
// blank lines and lines starting with '#' are skipped.
#pragma once
#include <string>
#include <vector>

#include "claydem/scenario/scenario.h"

namespace claydem::io {

// Reads `path`; throws scenario::InputError naming the file and the line on a missing file, a
// row that is not two numbers, a displacement outside [-10, 10] m or a load outside
// [-1e6, 1e6] kN/m2, or fewer than 2 points.
scenario::ReferenceCurve read_reference_curve(const std::string& path, const std::string& label);

// The curve as read back by read_reference_curve: "displacement_m,load_kPa" and its rows.
std::string reference_curve_csv(const scenario::ReferenceCurve& c);

}  // namespace claydem::io
