// claydem::io cover reader -- a [cover] section (layers bottom-up over a moving base) read
// and expanded into the scenario's [[erdf]] boxes, walls and stages and its [cap_cover]
// geometry (docs/cover.md). Internal to io/: scenario_reader.cpp calls it once the
// materials and pairs are read.
#pragma once
#include <toml++/toml.h>

#include "claydem/io/toml_section.h"
#include "claydem/spec/scenario.h"

namespace claydem::io {

// `s` the [cover] section, `t` its table (for the [[cover.layer]] entries).
void read_cover(spec::Scenario& sc, toml_read::Section& s, const toml::table& t);

// The settlement (or heave) of the profile `profile` ("cosine" | "gaussian" | "plateau")
// of width w at x, as a fraction of its largest (1 on the axis, 0 beyond |x| = w / 2);
// "plateau": 1 over |x| <= w/2 - ramp, a half cosine down to 0 over the `ramp` at each edge.
double trough_shape(const std::string& profile, double w, double x, double ramp = 0.0);

}  // namespace claydem::io
