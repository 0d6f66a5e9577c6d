#include "claydem/io/keys.h"

#include <cmath>
#include <sstream>

namespace claydem::io {

namespace {
using T = KeyType;
constexpr double I = kInf;
// clang-format off
constexpr SectionSpec kSections[] = {
  {"", false, true, "Top level."},
  {"simulation", false, false, "Global settings of the run."},
  {"material", true, true, "A material: per-particle properties (PFC2D convention: a contact "
   "combines the two particles' kn, ks in series)."},
  {"pair", true, false, "Contact law of a material pair (overrides the default: series "
   "stiffness, smaller mu, no bond)."},
  {"disc", true, false, "One disc given explicitly."},
  {"particles_csv", true, false, "Discs read from a CSV file with header x,y,r,material."},
  {"cluster", true, false, "A rigid cluster of discs (one body; mass of the union)."},
  {"hex_block", true, false, "A hexagonal block of touching discs."},
  {"wall", true, false, "A wall: straight segment or infinite line."},
  {"stage", true, true, "A stage of the run: settings and stop criteria; stages run in order."},
  {"stage.bond", true, false, "Bonds installed at the start of the stage."},
  {"stage.wall", true, false, "Wall control from the start of the stage on."},
};

constexpr KeySpec kKeys[] = {
  {"", "title", T::kString, false, 0, 0, false, false, 0, "\"\"", "Free text shown in summary.json."},
  // simulation
  {"simulation", "seed", T::kInteger, false, 0, 9.0e15, false, false, 1, "1",
   "Seed of every random draw of the run."},
  {"simulation", "timestep_safety", T::kNumber, false, 0, 1, true, false, 0.2, "0.2",
   "Fraction of the critical timestep estimate sqrt(m/k) used as timestep."},
  {"simulation", "timestep_s", T::kNumber, false, 0, 1, true, false, 0, "estimated",
   "Forces a fixed timestep (s) instead of the estimate."},
  {"simulation", "skin_m", T::kNumber, false, 0, 1e3, true, false, 0, "0.5 x smallest radius",
   "Verlet skin (m): neighbour lists are rebuilt when a particle has moved skin/2."},
  {"simulation", "gravity_m_per_s2", T::kVec2, false, -1e4, 1e4, false, false, 0, "[0, -9.81]",
   "Gravity vector (m/s^2)."},
  {"simulation", "reorder_every", T::kInteger, false, 0, 1e9, false, false, 10, "10",
   "Reorder particles in memory by grid cell every n neighbour rebuilds (0: never)."},
  // material
  {"material", "name", T::kString, true, 0, 0, false, false, 0, "", "Unique name."},
  {"material", "density_kg_per_m3", T::kNumber, true, 0, 1e6, true, false, 0, "",
   "Density (kg/m^3); a disc of radius R has mass rho pi R^2 per metre of thickness."},
  {"material", "kn_N_per_m", T::kNumber, true, 0, 1e15, true, false, 0, "",
   "Particle normal stiffness kn (N/m)."},
  {"material", "ks_N_per_m", T::kNumber, true, 0, 1e15, false, false, 0, "",
   "Particle shear stiffness ks (N/m)."},
  {"material", "mu", T::kNumber, true, 0, 100, false, false, 0, "", "Friction coefficient."},
  // pair
  {"pair", "materials", T::kStringList, true, 0, 0, false, false, 0, "",
   "The two material names (either order; the same name twice for like pairs)."},
  {"pair", "stiffness", T::kString, false, 0, 0, false, false, 0, "\"series\"",
   "\"series\": contact stiffness kn1 kn2/(kn1+kn2) from the materials; \"contact\": "
   "kn_N_per_m and ks_N_per_m below are the contact stiffnesses."},
  {"pair", "kn_N_per_m", T::kNumber, false, 0, 1e15, true, false, 0, "",
   "Contact normal stiffness (N/m), with stiffness = \"contact\"."},
  {"pair", "ks_N_per_m", T::kNumber, false, 0, 1e15, false, false, 0, "",
   "Contact shear stiffness (N/m), with stiffness = \"contact\"."},
  {"pair", "mu", T::kNumber, false, 0, 100, false, false, 0, "min of the two",
   "Friction coefficient of the pair."},
  {"pair", "bond_rule", T::kString, false, 0, 0, false, false, 0, "\"none\"",
   "Bond failure rule: none, pfc (eq. 6), law1 (eq. 7), law2 (eq. 8), law3 (eq. 9)."},
  {"pair", "an_N_per_m", T::kNumber, false, 0, 1e15, false, false, 0, "0",
   "Normal adherence a_n (N/m): tensile strength Cn = a_n Dmin/2."},
  {"pair", "as_N_per_m", T::kNumber, false, 0, 1e15, false, false, 0, "0",
   "Shear adherence a_s (N/m): shear strength Cs = a_s Dmin/2."},
  {"pair", "damping_ratio", T::kNumber, false, 0, 1, false, false, 0, "0",
   "Viscous normal damping, fraction of critical."},
  // disc
  {"disc", "x_m", T::kNumber, true, -1e9, 1e9, false, false, 0, "", "Centre x (m)."},
  {"disc", "y_m", T::kNumber, true, -1e9, 1e9, false, false, 0, "", "Centre y (m)."},
  {"disc", "r_m", T::kNumber, true, 0, 1e6, true, false, 0, "", "Radius (m)."},
  {"disc", "material", T::kString, true, 0, 0, false, false, 0, "", "Material name."},
  {"disc", "vx_m_per_s", T::kNumber, false, -1e6, 1e6, false, false, 0, "0", "Initial velocity x."},
  {"disc", "vy_m_per_s", T::kNumber, false, -1e6, 1e6, false, false, 0, "0", "Initial velocity y."},
  {"disc", "omega_rad_per_s", T::kNumber, false, -1e9, 1e9, false, false, 0, "0", "Initial spin."},
  // particles_csv
  {"particles_csv", "file", T::kString, true, 0, 0, false, false, 0, "",
   "CSV path, relative to the scenario file: header x,y,r,material then one disc a row "
   "(metres; material by name)."},
  // cluster
  {"cluster", "material", T::kString, true, 0, 0, false, false, 0, "", "Material name."},
  {"cluster", "discs", T::kTriples, true, -1e9, 1e9, false, false, 0, "",
   "Member discs [[x_m, y_m, r_m], ...] in world coordinates (at least one)."},
  {"cluster", "vx_m_per_s", T::kNumber, false, -1e6, 1e6, false, false, 0, "0", "Initial velocity x."},
  {"cluster", "vy_m_per_s", T::kNumber, false, -1e6, 1e6, false, false, 0, "0", "Initial velocity y."},
  {"cluster", "omega_rad_per_s", T::kNumber, false, -1e9, 1e9, false, false, 0, "0", "Initial spin."},
  // hex_block
  {"hex_block", "material", T::kString, true, 0, 0, false, false, 0, "", "Material name."},
  {"hex_block", "origin_m", T::kVec2, false, -1e9, 1e9, false, false, 0, "[0, 0]",
   "Lower-left corner of the block (m)."},
  {"hex_block", "nx", T::kInteger, true, 1, 1e5, false, false, 0, "", "Discs per row."},
  {"hex_block", "ny", T::kInteger, true, 1, 1e5, false, false, 0, "", "Rows."},
  {"hex_block", "r_m", T::kNumber, true, 0, 1e6, true, false, 0, "", "Disc radius (m)."},
  {"hex_block", "jitter", T::kNumber, false, 0, 1, false, true, 0, "0",
   "Each radius shrunk by a random factor in [1 - jitter, 1]."},
  // wall
  {"wall", "name", T::kString, true, 0, 0, false, false, 0, "", "Unique name (history columns)."},
  {"wall", "type", T::kString, true, 0, 0, false, false, 0, "",
   "\"segment\" (two-sided, p0_m to p1_m) or \"line\" (half-plane: point_m, normal)."},
  {"wall", "p0_m", T::kVec2, false, -1e9, 1e9, false, false, 0, "", "Segment start (m)."},
  {"wall", "p1_m", T::kVec2, false, -1e9, 1e9, false, false, 0, "", "Segment end (m)."},
  {"wall", "point_m", T::kVec2, false, -1e9, 1e9, false, false, 0, "", "A point of the line (m)."},
  {"wall", "normal", T::kVec2, false, -1e9, 1e9, false, false, 0, "",
   "Normal of the line, toward the particles (normalised on reading)."},
  {"wall", "material", T::kString, true, 0, 0, false, false, 0, "",
   "Material name; wall-particle contacts use the pair law of (particle, wall) materials."},
  {"wall", "velocity_m_per_s", T::kVec2, false, -1e6, 1e6, false, false, 0, "[0, 0]",
   "Prescribed velocity (m/s)."},
  // stage
  {"stage", "name", T::kString, true, 0, 0, false, false, 0, "", "Stage name."},
  {"stage", "local_damping", T::kNumber, false, 0, 1, false, true, 0.7, "0.7",
   "Local non-viscous damping alpha: F <- F (1 - alpha sign(F v)) per degree of freedom."},
  {"stage", "max_steps", T::kInteger, false, 1, 1e12, false, false, 0, "no limit",
   "Stop after this many steps (at least one of max_steps, max_time_s is required)."},
  {"stage", "max_time_s", T::kNumber, false, 0, 1e9, true, false, 0, "no limit",
   "Stop after this much simulated time (s)."},
  {"stage", "min_steps", T::kInteger, false, 0, 1e12, false, false, 0, "0",
   "Steps before the unbalanced-force criterion is looked at."},
  {"stage", "stop_unbalanced_ratio", T::kNumber, false, 0, 1, true, false, 0, "not used",
   "Stop when mean unbalanced force / mean contact force falls below this."},
  {"stage", "check_every", T::kInteger, false, 1, 1e9, false, false, 100, "100",
   "Steps between two checks of the stop criteria."},
  {"stage", "history_every", T::kInteger, false, 1, 1e12, false, false, 100, "100",
   "Steps between two rows of history.csv."},
  // stage.bond
  {"stage.bond", "materials", T::kStringList, false, 0, 0, false, false, 0, "any",
   "Two material names: bond the pairs of these materials (whose pair law has a bond rule)."},
  {"stage.bond", "gap_tolerance_m", T::kNumber, false, 0, 1e3, false, false, 0, "0",
   "Pairs closer than this gap (m) are bonded; touching pairs always are."},
  // stage.wall
  {"stage.wall", "name", T::kString, true, 0, 0, false, false, 0, "", "Wall name."},
  {"stage.wall", "velocity_m_per_s", T::kVec2, false, -1e6, 1e6, false, false, 0, "",
   "Prescribed velocity from now on (m/s)."},
  {"stage.wall", "servo_force_N", T::kNumber, false, -1e15, 1e15, false, false, 0, "",
   "Servo target: normal force (N per metre) the particles exert on the wall."},
  {"stage.wall", "servo_max_speed_m_per_s", T::kNumber, false, 0, 1e6, true, false, 0, "",
   "Speed cap of the servo (required with servo_force_N)."},
  {"stage.wall", "servo_gain", T::kNumber, false, 0, 1, true, false, 0.5, "0.5",
   "Fraction of the stable gain 1/(sum of wall contact stiffnesses x dt)."},
};
// clang-format on

std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string_view type_name(KeyType t) {
  switch (t) {
    case T::kNumber: return "number";
    case T::kInteger: return "integer";
    case T::kString: return "string";
    case T::kBool: return "boolean";
    case T::kVec2: return "[x, y]";
    case T::kStringList: return "[name, name]";
    case T::kTriples: return "[[x, y, r], ...]";
  }
  return "?";
}
}  // namespace

std::span<const KeySpec> key_table() { return kKeys; }
std::span<const SectionSpec> section_table() { return kSections; }

const KeySpec* find_key(std::string_view section, std::string_view key) {
  for (const auto& k : kKeys)
    if (k.section == section && k.key == key) return &k;
  return nullptr;
}

std::string range_text(const KeySpec& k) {
  return std::string(k.lo_open ? "(" : "[") + num(k.lo) + ", " + num(k.hi) +
         (k.hi_open ? ")" : "]");
}

std::string key_reference_markdown() {
  std::ostringstream o;
  o << "# Scenario reference\n\n"
       "Generated by `claydem keys` from the reader's own key table "
       "(src/claydem/io/keys.cpp); do not edit by hand.\n"
       "Units are SI and part of the key names. Any key not listed is an error.\n";
  for (const auto& s : kSections) {
    o << "\n## " << (s.name.empty() ? "top level" : (s.array ? "[[" : "[") + std::string(s.name) +
                                                         (s.array ? "]]" : "]"))
      << (s.required ? " (required)" : "") << "\n\n"
      << s.doc << "\n\n| key | type | required | range | default | meaning |\n"
      << "|---|---|---|---|---|---|\n";
    for (const auto& k : kKeys) {
      if (k.section != s.name) continue;
      const bool numeric = k.type == T::kNumber || k.type == T::kInteger;
      o << "| `" << k.key << "` | " << type_name(k.type) << " | " << (k.required ? "yes" : "no")
        << " | " << (numeric ? range_text(k) : "") << " | " << k.def_text << " | " << k.doc
        << " |\n";
    }
  }
  return o.str();
}

}  // namespace claydem::io
