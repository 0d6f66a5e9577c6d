// claydem::contact bond range -- an opt-in term of a pair law (law_term.h): bonds are also
// installed across gaps smaller than bond_range times the mean radius (ri + rj)/2, with
// their rest overlap u0 (< 0, the gap) kept in the contact's row (term_row.h), so that a
// bond starts unstressed and fn = kn (overlap - u0) while it holds (YADE JCFpm's
// interaction radius). Bonds are installed by Simulation::install_bonds.
#pragma once
#include <span>
#include <string_view>

#include "claydem/contact/law_term.h"

namespace claydem::contact {

struct BondRange {
  double factor = 0.0;  // the range as a multiple of the mean radius (0: touching pairs only)

  static constexpr std::string_view kName = "bond interaction range";
  static constexpr std::string_view kOnText = "a bond_rule";
  static constexpr bool kNeedsBond = true;

  bool active() const { return factor > 0.0; }
  bool valid() const { return factor >= 0.0; }
  // the largest gap a bond is installed across between discs of radii ri, rj
  double gap(double ri, double rj) const { return factor * 0.5 * (ri + rj); }
  static std::span<const TermParam<BondRange>> params();
  static std::span<const TermField<BondRange>> state();
};

namespace bond_range_decl {
using R = BondRange;
inline constexpr TermParam<R> kParams[] = {
    {"bond_range",
     ParamKind::kNumber,
     0,
     5,
     false,
     false,
     0,
     "0",
     "Interaction range: bonds are also installed across gaps below bond_range x the mean "
     "radius (ri + rj)/2, at rest (their gap is their rest length); needs a bond_rule.",
     {},
     [](const R& t) { return t.factor; },
     [](R& t, double v) { t.factor = v; },
     true},
};
inline constexpr TermField<R> kState[] = {{"factor", kParams[0].get, kParams[0].set}};
}  // namespace bond_range_decl

inline std::span<const TermParam<BondRange>> BondRange::params() {
  return bond_range_decl::kParams;
}
inline std::span<const TermField<BondRange>> BondRange::state() {
  return bond_range_decl::kState;
}

}  // namespace claydem::contact
