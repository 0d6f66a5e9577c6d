// claydem::io render -- a picture of the model state (Cairo, PNG).
// Discs filled by material (a fixed palette), discs that lost a bond outlined in red,
// discs holding a bond that yielded in shear (law2/law3: kept, plastic) outlined in orange,
// bond-failure points as red dots (tensile) or orange crosses (shear), walls in black.
#pragma once
#include <string>

#include "claydem/step/simulation.h"

namespace claydem::io {

void render_png(const step::Simulation& sim, const std::string& path, const std::string& title,
                int width_px = 1600);

}  // namespace claydem::io
