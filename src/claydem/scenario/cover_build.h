// claydem::scenario cover build -- a cover described by its layers over a moving base
// (CoverSpec, docs/cover.md) expanded into a scenario's ballast, walls, stages and
// [cap_cover] geometry, from C++ or Python as from a [cover] section (io/cover_reader reads
// the section, then calls this).
//   the layers: sc.erdf holds their ERDF boxes, bottom-up, before the call;
//   the surcharge: a ballast of loose grains on the top face, three of the top layer's mean
//     diameters thick, a material of its own whose density makes it weigh surcharge_Pa;
//   walls: ground, the moving part (a plate with its skirts, a trapdoor with its pit walls,
//     or `segments` trough or heave segments moving as the profile), ground, two side lines;
//   stages: `settle` (gravity, the base fixed), then `lift` (a rising base) or `settlement`,
//     the bonded layers' bonds installed at its start, the base ramped to `speed`;
//   the title, when the scenario has none, says what the cover is.
#pragma once
#include <string>

#include "claydem/scenario/scenario.h"

namespace claydem::scenario {

void build_cover(Scenario& sc);

// The settlement (or heave) of the profile `profile` ("cosine" | "gaussian" | "plateau")
// of width w at x, as a fraction of its largest (1 on the axis, 0 beyond |x| = w / 2);
// "plateau": 1 over |x| <= w/2 - ramp, a half cosine down to 0 over the `ramp` at each edge.
double trough_shape(const std::string& profile, double w, double x, double ramp = 0.0);

}  // namespace claydem::scenario
