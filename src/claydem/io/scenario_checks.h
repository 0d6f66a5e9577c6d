// claydem::io scenario checks -- what the reader checks of a scenario as a whole, after its
// keys: discs that overlap by more than half the smaller radius (check_overlaps), and
// particles that would fall out of the model under gravity (check_supported: every disc
// must be held by a wall below it). Both throw scenario::InputError naming the file.
#pragma once
#include "claydem/scenario/scenario.h"

namespace claydem::io {

void check_overlaps(const scenario::Scenario& sc);
void check_supported(const scenario::Scenario& sc);

}  // namespace claydem::io
