// claydem::io cover reader -- a [cover] section (layers bottom-up over a moving base) read
// into the scenario's CoverSpec and its layers' [[erdf]] boxes, every key checked; then
// spec::build_cover (spec/cover_build.h) expands it into the ballast, walls, stages and
// [cap_cover] geometry (docs/cover.md). Internal to io/: scenario_reader.cpp calls it once the
// materials and pairs are read.
#pragma once
#include <toml++/toml.h>

#include "claydem/io/toml_section.h"
#include "claydem/spec/cover_build.h"
#include "claydem/spec/scenario.h"

namespace claydem::io {

// `s` the [cover] section, `t` its table (for the [[cover.layer]] entries).
void read_cover(spec::Scenario& sc, toml_read::Section& s, const toml::table& t);

// (the profile's shape: spec::trough_shape, spec/cover_build.h)
using spec::trough_shape;

}  // namespace claydem::io
