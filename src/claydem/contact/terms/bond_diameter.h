// claydem::contact bond diameter -- an opt-in term of a pair law (law_term.h): the radius
// R in the bond strengths Cn = an R, Cs = as R. By default R = min(ri, rj), the pair's
// D_min / 2; with bond_diameter = "sample" it is the smallest radius of the pair's two
// materials in the model (the paper's "C_n = a_n D_min / 2" read with the sample's D_min),
// set once the particles exist (Simulation::refresh_bond_radius) and kept in checkpoints.
#pragma once
#include <span>
#include <string_view>

#include "claydem/contact/law_term.h"

namespace claydem::contact {

struct BondDiameter {
  bool sample = false;  // the strengths from the sample's D_min
  double radius = 0.0;  // > 0: the radius R of the strengths, else the pair's min(ri, rj)

  static constexpr std::string_view kName = "bond strength diameter";
  static constexpr std::string_view kOnText = "bond_diameter = \"sample\"";
  static constexpr bool kNeedsBond = false;

  bool active() const { return sample || radius > 0.0; }
  bool valid() const { return radius >= 0.0; }
  // the radius of the bond strengths of a pair whose smaller radius is rmin
  double strength_radius(double rmin) const { return radius > 0.0 ? radius : rmin; }
  static std::span<const TermParam<BondDiameter>> params();
  static std::span<const TermField<BondDiameter>> state();
};

namespace bond_diameter_decl {
using R = BondDiameter;
inline constexpr std::string_view kChoices[] = {"pair", "sample"};
inline constexpr TermParam<R> kParams[] = {
    {"bond_diameter", ParamKind::kChoice, 0, 0, false, false, 0, "\"pair\"",
     "D_min in Cn = a_n Dmin/2, Cs = a_s Dmin/2: \"pair\" (the smaller disc of the pair) or "
     "\"sample\" (the smallest disc of the pair's materials, the paper's D_min).",
     kChoices, [](const R& t) { return t.sample ? 1.0 : 0.0; },
     [](R& t, double v) { t.sample = v != 0.0; }, false},
};
inline constexpr TermField<R> kState[] = {
    {"sample", kParams[0].get, kParams[0].set},
    {"radius", [](const R& t) { return t.radius; }, [](R& t, double v) { t.radius = v; }},
};
}  // namespace bond_diameter_decl

inline std::span<const TermParam<BondDiameter>> BondDiameter::params() {
  return bond_diameter_decl::kParams;
}
inline std::span<const TermField<BondDiameter>> BondDiameter::state() {
  return bond_diameter_decl::kState;
}

}  // namespace claydem::contact
