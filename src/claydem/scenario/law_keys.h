// claydem::scenario law keys -- the number and choice keys of a [[material]] and of the
// paper's linear law in a [[pair]], declared once (core/key_decl.h), as the law's opt-in
// terms declare theirs (contact/terms/). The key table, the scenario reader, the
// calibration's free parameters and setters and the calibrated.toml writer read them.
// The text keys that name things (a material's name, a pair's materials) stay in the key
// table (io/keys.cpp); the rules across keys (kn_N_per_m of a pair only with stiffness =
// "contact", strengths only with a bond_rule) stay in the reader.
#pragma once
#include <span>
#include <string_view>

#include "claydem/contact/linear_law.h"
#include "claydem/core/key_decl.h"
#include "claydem/core/material.h"
#include "claydem/scenario/scenario.h"

namespace claydem::scenario {

namespace law_keys_decl {
using core::KeyDecl;
using core::ParamKind;
using M = core::Material;
using P = PairSpec;
inline constexpr std::string_view kStiffnessChoices[] = {"series", "contact"};

// clang-format off
inline constexpr KeyDecl<M> kMaterial[] = {
  {"density_kg_per_m3", ParamKind::kNumber, 0, 1e6, true, false, 0, "",
   "Density (kg/m^3); a disc of radius R has mass rho pi R^2 per metre of thickness.", {},
   [](const M& m) { return m.density; }, [](M& m, double v) { m.density = v; }, false, true},
  {"kn_N_per_m", ParamKind::kNumber, 0, 1e15, true, false, 0, "",
   "Particle normal stiffness kn (N/m).", {},
   [](const M& m) { return m.kn; }, [](M& m, double v) { m.kn = v; }, true, true, "kn"},
  {"ks_N_per_m", ParamKind::kNumber, 0, 1e15, false, false, 0, "",
   "Particle shear stiffness ks (N/m).", {},
   [](const M& m) { return m.ks; }, [](M& m, double v) { m.ks = v; }, true, true, "ks"},
  {"mu", ParamKind::kNumber, 0, 100, false, false, 0, "", "Friction coefficient.", {},
   [](const M& m) { return m.mu; }, [](M& m, double v) { m.mu = v; }, true, true, "mu"},
};

inline constexpr KeyDecl<P> kPair[] = {
  {"stiffness", ParamKind::kChoice, 0, 0, false, false, 0, "\"series\"",
   "\"series\": contact stiffness kn1 kn2/(kn1+kn2) from the materials; \"contact\": "
   "kn_N_per_m and ks_N_per_m below are the contact stiffnesses.", kStiffnessChoices,
   [](const P& p) { return p.contact_stiffness ? 1.0 : 0.0; },
   [](P& p, double v) { p.contact_stiffness = v != 0.0; }, false},
  {"kn_N_per_m", ParamKind::kNumber, 0, 1e15, true, false, 0, "",
   "Contact normal stiffness (N/m), with stiffness = \"contact\".", {},
   [](const P& p) { return p.kn; }, [](P& p, double v) { p.kn = v; }, false, false, {},
   [](const P& p) { return p.contact_stiffness; }},
  {"ks_N_per_m", ParamKind::kNumber, 0, 1e15, false, false, 0, "",
   "Contact shear stiffness (N/m), with stiffness = \"contact\".", {},
   [](const P& p) { return p.ks; }, [](P& p, double v) { p.ks = v; }, false, false, {},
   [](const P& p) { return p.contact_stiffness; }},
  {"mu", ParamKind::kNumber, 0, 100, false, false, 0, "min of the two",
   "Friction coefficient of the pair.", {},
   [](const P& p) { return p.mu.value_or(0.0); }, [](P& p, double v) { p.mu = v; }, true, false,
   "mu", [](const P& p) { return p.mu.has_value(); }},
  {"bond_rule", ParamKind::kChoice, 0, 0, false, false, 0, "\"none\"",
   "Bond failure rule: none, pfc (eq. 6), law1 (eq. 7), law2 (eq. 8), law3 (eq. 9).",
   contact::kBondRuleNames,
   [](const P& p) { return static_cast<double>(p.rule); },
   [](P& p, double v) { p.rule = static_cast<contact::BondRule>(static_cast<int>(v)); }, false},
  {"an_N_per_m", ParamKind::kNumber, 0, 1e15, false, false, 0, "0",
   "Normal adherence a_n (N/m): tensile strength Cn = a_n Dmin/2.", {},
   [](const P& p) { return p.an; }, [](P& p, double v) { p.an = v; }, true, false, "an"},
  {"as_N_per_m", ParamKind::kNumber, 0, 1e15, false, false, 0, "0",
   "Shear adherence a_s (N/m): shear strength Cs = a_s Dmin/2.", {},
   [](const P& p) { return p.as; }, [](P& p, double v) { p.as = v; }, true, false, "as"},
  {"damping_ratio", ParamKind::kNumber, 0, 1, false, false, 0, "0",
   "Viscous normal damping, fraction of critical.", {},
   [](const P& p) { return p.damping_ratio; }, [](P& p, double v) { p.damping_ratio = v; },
   false},
};
// clang-format on
}  // namespace law_keys_decl

// A [[material]]'s number keys (after its name).
inline std::span<const core::KeyDecl<core::Material>> material_keys() {
  return law_keys_decl::kMaterial;
}
// A [[pair]]'s linear-law keys (after its materials; the terms' keys follow).
inline std::span<const core::KeyDecl<PairSpec>> pair_law_keys() {
  return law_keys_decl::kPair;
}

}  // namespace claydem::scenario
