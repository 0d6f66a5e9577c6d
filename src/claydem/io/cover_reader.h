// claydem::io cover reader -- a [cover] section (layers bottom-up over a moving base) read
// into the scenario's CoverSpec and its layers' [[erdf]] boxes, every key checked; then
// scenario::build_cover (scenario/cover_build.h) expands it into the ballast, walls, stages and
// [cap_cover] geometry (docs/cover.md). Internal to io/: scenario_reader.cpp calls it once the
// materials and pairs are read.
#pragma once
#include <toml++/toml.h>

#include "claydem/io/toml_section.h"
#include "claydem/scenario/cover_build.h"
#include "claydem/scenario/scenario.h"

namespace claydem::io {

// `s` the [cover] section, `t` its table (for the [[cover.layer]] entries).
void read_cover(scenario::Scenario& sc, toml_read::Section& s, const toml::table& t);

// (the profile's shape: scenario::trough_shape, scenario/cover_build.h)
using scenario::trough_shape;

}  // namespace claydem::io
