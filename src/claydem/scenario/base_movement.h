// claydem::scenario base movement -- the modes of the movement of a cover's base, each as
// it describes itself: its name in [cover] mode, whether the base is one segment or many
// along a profile, whether it rises or settles, its words and history.csv / load_curve.csv
// columns, and the words of a cover's default title. The plate of the bursting test rises
// (upthrust); a trapdoor (a central segment) or a settlement trough (many short segments
// following a profile) goes down, as waste settles; a heave is a trough upside down (the
// segments rise along the profile: an upthrust without the plate's square corners). The
// [cover] reader, the cover's builder, the summary, the figures and the reports read this
// table.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace claydem::scenario {

enum class BaseMovement : uint8_t { kPlate, kTrapdoor, kTrough, kHeave };

struct MovementNames {
  const char* mode;         // [cover] mode and summary.json "movement"
  const char* column;       // the movement, m
  const char* load_column;  // the base load, kPa
  const char* words;        // in titles and axis labels
  const char* load_words;
};

struct MovementMode {
  BaseMovement movement;
  MovementNames names;
  bool profiled;      // many short segments along a profile (else one central segment)
  bool rises;         // the base rises rather than settles
  const char* title;  // a cover's default title ("trough settling"; a profile's name first)
};

inline constexpr MovementMode kMovementModes[] = {
    {BaseMovement::kPlate,
     {"plate", "plate_displacement_m", "plate_load_kPa", "plate displacement", "load on the plate"},
     false,
     true,
     "plate lifted"},
    {BaseMovement::kTrapdoor,
     {"trapdoor", "settlement_m", "base_load_kPa", "trapdoor settlement", "load on the trapdoor"},
     false,
     false,
     "trapdoor lowered"},
    {BaseMovement::kTrough,
     {"trough", "settlement_m", "base_load_kPa", "trough settlement (centre)",
      "load on the trough"},
     true,
     false,
     "trough settling"},
    {BaseMovement::kHeave,
     {"heave", "lift_m", "base_load_kPa", "heave (centre)", "load on the rising base"},
     true,
     true,
     "heave rising"},
};

inline const MovementMode& movement_mode(BaseMovement m) {
  for (const MovementMode& k : kMovementModes)
    if (k.movement == m) return k;
  return kMovementModes[0];
}
inline const MovementMode* find_movement_mode(std::string_view name) {
  for (const MovementMode& k : kMovementModes)
    if (name == k.names.mode) return &k;
  return nullptr;
}
// "\"plate\", \"trapdoor\", ..." for messages.
inline std::string movement_mode_list() {
  std::string s;
  for (const MovementMode& k : kMovementModes)
    s += (s.empty() ? "\"" : ", \"") + std::string(k.names.mode) + "\"";
  return s;
}

inline MovementNames movement_names(BaseMovement m) {
  return movement_mode(m).names;
}
// From a summary's "movement" (absent in folders written before there were covers: a plate).
inline MovementNames movement_names(const std::string& mode) {
  const MovementMode* k = find_movement_mode(mode);
  return (k ? *k : kMovementModes[0]).names;
}
// The base rises (plate, heave) rather than settles.
inline bool base_rises(BaseMovement m) {
  return movement_mode(m).rises;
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

}  // namespace claydem::scenario
