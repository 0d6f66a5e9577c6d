// claydem::scenario base movement names -- the words and history.csv / load_curve.csv columns
// of the movement of a cover's base: the plate's lift (the bursting test's upthrust), or
// the settlement, positive downwards, of a trapdoor or a trough's centre.
#pragma once
#include <string>

#include "claydem/scenario/scenario.h"

namespace claydem::scenario {

struct MovementNames {
  const char* mode;         // summary.json "movement"
  const char* column;       // the movement, m
  const char* load_column;  // the base load, kPa
  const char* words;        // in titles and axis labels
  const char* load_words;
};

inline MovementNames movement_names(BaseMovement m) {
  switch (m) {
    case BaseMovement::kTrapdoor:
      return {"trapdoor", "settlement_m", "base_load_kPa", "trapdoor settlement",
              "load on the trapdoor"};
    case BaseMovement::kTrough:
      return {"trough", "settlement_m", "base_load_kPa", "trough settlement (centre)",
              "load on the trough"};
    case BaseMovement::kHeave:
      return {"heave", "lift_m", "base_load_kPa", "heave (centre)", "load on the rising base"};
    default:
      return {"plate", "plate_displacement_m", "plate_load_kPa", "plate displacement",
              "load on the plate"};
  }
}

// The events of a cover's run over a moving base, in their order, each with the
// summary.json keys of the base's movement and of the distortion at it (report.txt and
// report.html list them).
struct MovementEvent {
  const char* words;
  const char* displacement_key;
  const char* distortion_key;
};
inline constexpr MovementEvent kMovementEvents[] = {
    {"first crack", "first_crack_displacement_m", "distortion_at_first_crack"},
    {"a crack crosses the clay (link rule)", "through_crack_displacement_m",
     "distortion_at_through_crack"},
    {"the barrier stops sealing", "tightness_lost_displacement_m",
     "distortion_at_loss_of_tightness"},
    {"end of the run", "final_displacement_m", "final_distortion"},
};

// From a summary's "movement" (absent in folders written before there were covers: a plate).
inline MovementNames movement_names(const std::string& mode) {
  return movement_names(mode == "trapdoor" ? BaseMovement::kTrapdoor
                        : mode == "trough" ? BaseMovement::kTrough
                        : mode == "heave"  ? BaseMovement::kHeave
                                           : BaseMovement::kPlate);
}

}  // namespace claydem::scenario
