// claydem::scenario cover build -- a cover described by its layers over a moving base
// (CoverSpec, docs/cover.md) expanded into a scenario's generated samples, walls, stages
// and [cap_cover] geometry, from C++ or Python as from a [cover] section (io/cover_reader
// parses the section into sc.cover, then calls this). Building again (after a change of
// sc.cover) replaces what the last build made.
//   the layers: stacked bottom-up from y = 0, each an ERDF box the profile's width wide, its
//     count given or from its mean diameter, its seed the scenario's k-th; the barrier the
//     one marked, else the one bonded layer;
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

// Throws InputError naming the layer's table, the key, its value and the allowed range for
// a layer that cannot be generated.
void build_cover(Scenario& sc);

// A layer's particle count (`count`, or from mean_diameter over the layer's solid area)
// and whether three mean diameters fit in its thickness, for a profile `width` wide: the
// key at fault and why ("" when it can be generated). Sets l.count.
struct CoverProblem {
  std::string key, message;
};
CoverProblem size_layer(CoverLayerSpec& l, double width);
// The rules across the [cover] keys (widths, skirt, profile, segments, a surcharge's
// gravity): the key at fault and why, "" when the cover can be built. `gravity_y` is the
// scenario's.
CoverProblem check_cover(const CoverSpec& c, double gravity_y);

// The settlement (or heave) of the profile `profile` ("cosine" | "gaussian" | "plateau")
// of width w at x, as a fraction of its largest (1 on the axis, 0 beyond |x| = w / 2);
// "plateau": 1 over |x| <= w/2 - ramp, a half cosine down to 0 over the `ramp` at each edge.
double trough_shape(const std::string& profile, double w, double x, double ramp = 0.0);

}  // namespace claydem::scenario
