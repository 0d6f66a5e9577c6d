// claydem::io law TOML -- a material and a pair law written back as the [[material]] and
// [[pair]] blocks the scenario reader reads, from the same declarations
// (scenario/law_keys.h, contact/terms/): every key the value holds, each number as the
// shortest text that reads back as the same double. calibrated.toml is written with it.
#pragma once
#include <string>

#include "claydem/core/material.h"
#include "claydem/scenario/scenario.h"

namespace claydem::io {

// "[[material]]\nname = ...\n" and its number keys.
std::string material_toml(const core::Material& m);
// "[[pair]]\nmaterials = [...]\n", its linear law's keys and those of the terms it switches
// on; the material names from `sc`.
std::string pair_toml(const scenario::Scenario& sc, const scenario::PairSpec& p);
// The shortest text that reads back as the same double.
std::string shortest_double(double v);

}  // namespace claydem::io
