// claydem::contact flat joint -- an opt-in term of a pair law (law_term.h): the bond an
// interface (Potyondy 2012, in 2D) of half-width flat_joint_radius min(ri, rj) split into
// N elements at s_e = -h + (e + 1/2) 2h/N along the tangent. Each element has normal and
// shear stiffness kn/N, ks/N, opening overlap - u0 + theta s_e (theta: the relative
// rotation of j against i since the bond), tensile and shear strengths Cn/N, Cs/N, and
// the pair's bond rule applied to it alone (pfc/law1: an element lost in shear then
// slides; law2/law3: held at its limit); a broken element carries compression and
// Coulomb friction, no tension. The contact's force is the elements' sum and its moment
// M = sum fn_e s_e, so that a partly broken contact still resists rotation. The bond is
// lost when its last element breaks; the interface is dropped when, with no element
// bonded, every element is open, and the pair is then an ordinary contact of the law.
// Its state is the contact's row (term_row.h: theta, the elements' mask, the opening,
// the elements' shear forces) and moment.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string_view>

#include "claydem/contact/law_term.h"
#include "claydem/contact/linear_law.h"
#include "claydem/contact/term_row.h"

namespace claydem::contact {

// Position of element e of n along the tangent, h the half-width.
inline double fj_position(double h, int n, int e) {
  return -h + (e + 0.5) * (2.0 * h / n);
}

struct FlatJoint {
  int32_t elements = 0;  // N (0: the paper's point bond)
  double radius = 1.0;   // the interface's half-width, times the smaller radius

  static constexpr std::string_view kName = "flat joint";
  static constexpr std::string_view kOnText = "bond_model = \"flat_joint\"";
  static constexpr bool kNeedsBond = true;

  bool active() const { return elements > 0; }
  bool valid() const { return elements >= 0 && elements <= kMaxFjElements && radius > 0.0; }
  static std::span<const TermParam<FlatJoint>> params();
  static std::span<const TermField<FlatJoint>> state();

  // k_theta / r^2 bound for the stable timestep (the half-width radius r at most).
  double rotational_stiffness(double kn) const { return elements > 0 ? radius * radius * kn : 0.0; }

  // Spring energy of an active flat joint (J/m): its elements' normal and shear springs, at
  // the last force pass.
  double energy(const LinearLaw& L, double rmin, const double* row) const {
    const int n = elements;
    const double kne = L.kn / n, kse = L.ks / n, h = radius * rmin;
    const double ov = row[kExtOpening];
    const uint32_t mask = ext_mask(row);
    double u = 0.0;
    for (int e = 0; e < n; ++e) {
      const double ove = ov + row[kExtTheta] * fj_position(h, n, e);
      if (!(mask & (1u << e)) && ove <= 0.0) continue;
      const double fne = kne * ove, fse = row[kExtElements + e];
      if (kne > 0.0) u += 0.5 * fne * fne / kne;
      if (kse > 0.0) u += 0.5 * fse * fse / kse;
    }
    return u;
  }

  // The joint of an active interface (row's kFjActive set). Arguments as apply_law's,
  // plus domega = omega_j - omega_i, the row and the contact's moment; fs and flags are
  // updated as apply_law does (fs: the elements' shear sum; kBonded cleared with an event
  // when the last element breaks).
  ExtResult step(const LinearLaw& L, double overlap, double closing, double vs, double domega,
                 double dt, double m_eff, double rmin, double rbond, double& fs, uint8_t& flags,
                 double* row, double& moment_out) const {
    const int n = elements;
    const double kne = L.kn / n, kse = L.ks / n, h = radius * rmin;
    const double cne = L.an * rbond / n, cse = L.as * rbond / n;
    const bool max_form = L.max_form();
    const bool breaks = L.breaks_in_shear();
    const double theta = row[kExtTheta] + domega * dt;
    row[kExtTheta] = theta;
    const double ov = overlap - row[kExtRest];
    row[kExtOpening] = ov;
    const uint32_t mask0 = ext_mask(row);
    uint32_t mask = mask0;
    double fn_sum = 0.0, fs_sum = 0.0, moment = 0.0, slip = 0.0, released = 0.0;
    bool touching = false, last_tensile = false;
    for (int e = 0; e < n; ++e) {
      const uint32_t bit = 1u << e;
      const double s = fj_position(h, n, e);
      const double ove = ov + theta * s;
      double fne = kne * ove;
      const double fs0 = row[kExtElements + e];
      double fse = fs0 + kse * vs * dt;
      // the work past a limit (the leapfrog's own balance: at a steady limit, limit ds)
      const auto past = [&](double held) {
        return kse > 0.0 ? (fs0 * fse - 0.5 * fs0 * fs0 - 0.5 * held * held) / kse : 0.0;
      };
      bool bonded = mask & bit;
      if (bonded) {
        if (fne < 0.0 && -fne > cne) {  // lost in tension: carries nothing from now
          mask &= ~bit;
          released += 0.5 * fne * fne / kne + (kse > 0.0 ? 0.5 * fse * fse / kse : 0.0);
          row[kExtElements + e] = 0.0;
          last_tensile = true;
          continue;
        }
        const double mufn = L.mu * fne;
        const double limit = max_form ? std::max(cse, mufn) : std::max(0.0, cse + mufn);
        if (std::abs(fse) > limit) {
          if (breaks) {
            mask &= ~bit;
            bonded = false;
            last_tensile = false;
          } else {
            const double held = sign_of(fse) * limit;
            slip += past(held);
            fse = held;
            flags |= kYielded;
          }
        }
      }
      if (!bonded) {
        if (fne <= 0.0) {  // open: nothing; a spring just lost in shear across a gap releases
          if (mask0 & bit)
            released += 0.5 * fne * fne / kne + (kse > 0.0 ? 0.5 * fse * fse / kse : 0.0);
          row[kExtElements + e] = 0.0;
          continue;
        }
        const double flim = L.mu * fne;
        if (std::abs(fse) > flim) {
          const double held = sign_of(fse) * flim;
          slip += past(held);
          fse = held;
        }
      }
      row[kExtElements + e] = fse;
      fn_sum += fne;
      fs_sum += fse;
      moment += fne * s;
      touching = true;
    }
    const uint32_t bonded_bits = mask & ~kFjActive;
    if ((mask0 & ~kFjActive) != 0 && bonded_bits == 0)  // the last element broke
      flags =
          static_cast<uint8_t>((flags & ~kBonded) | (last_tensile ? kEventTensile : kEventShear));
    if (bonded_bits == 0 && !touching) {  // no bond, no element in contact: the interface goes
      mask = 0;
      row[kExtTheta] = 0.0;
      row[kExtRest] = 0.0;
      row[kExtOpening] = 0.0;
    }
    set_ext_mask(row, mask);
    moment_out = moment;
    fs = fs_sum;
    double ftot = fn_sum, visc = 0.0;
    if (L.beta > 0.0 && touching) {
      ftot += 2.0 * L.beta * std::sqrt(m_eff * L.kn) * closing;
      if (bonded_bits == 0 && ftot < 0.0) ftot = 0.0;
      visc = (ftot - fn_sum) * closing * dt;
    }
    if (touching)
      flags |= kTouching;
    else
      flags &= static_cast<uint8_t>(~kTouching);
    return {{ftot, fn_sum, slip, visc, released}, moment};
  }
};

namespace flat_joint_decl {
using R = FlatJoint;
inline constexpr std::string_view kModels[] = {"point", "flat_joint"};
inline constexpr TermParam<R> kParams[] = {
    {"bond_model", ParamKind::kChoice, 0, 0, false, false, 0, "\"point\"",
     "\"point\": the paper's contact bond; \"flat_joint\": an interface of "
     "flat_joint_elements elements that breaks element by element and carries a moment "
     "(docs/contact_laws.md); needs a bond_rule.",
     kModels, [](const R& t) { return t.elements > 0 ? 1.0 : 0.0; },
     [](R& t, double v) { t.elements = v != 0.0 ? std::max(t.elements, 1) : 0; }, false},
    {"flat_joint_elements",
     ParamKind::kInteger,
     1,
     16,
     false,
     false,
     4,
     "4",
     "Elements of a flat joint, with bond_model = \"flat_joint\".",
     {},
     [](const R& t) { return static_cast<double>(t.elements); },
     [](R& t, double v) {  // (a value read back out of range: invalid, see valid())
       t.elements = v >= 0.0 && v <= kMaxFjElements ? static_cast<int32_t>(v) : -1;
     },
     false},
    {"flat_joint_radius",
     ParamKind::kNumber,
     0,
     2,
     true,
     false,
     1,
     "1",
     "Half-width of a flat joint's interface as a multiple of the smaller radius.",
     {},
     [](const R& t) { return t.radius; },
     [](R& t, double v) { t.radius = v; },
     true},
};
inline constexpr TermField<R> kState[] = {
    {"elements", kParams[1].get, kParams[1].set},
    {"radius", kParams[2].get, kParams[2].set},
};
}  // namespace flat_joint_decl

inline std::span<const TermParam<FlatJoint>> FlatJoint::params() {
  return flat_joint_decl::kParams;
}
inline std::span<const TermField<FlatJoint>> FlatJoint::state() {
  return flat_joint_decl::kState;
}

}  // namespace claydem::contact
