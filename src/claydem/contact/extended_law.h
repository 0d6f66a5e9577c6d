// claydem::contact extended law -- the opt-in terms of a pair law that resist relative
// rotation or widen the bond's reach (PairLaw::extended()):
//   * rolling resistance (type C of Ai et al. 2011): a rolling spring of stiffness
//     k_r = rolling_stiffness kn R_r^2 (R_r = ri rj / (ri + rj)) on the relative rotation
//     of the two discs, its moment M held at mu_r R_r (fn + Cn) (fn the elastic
//     compression, Cn the tensile strength of an intact bond, 0 without one; the limit
//     never below 0), the work past the limit dissipated; on every touching or
//     bonded contact, or only on those without an intact bond (RollingOn);
//   * bond interaction range: bonds installed across gaps smaller than bond_range times
//     the mean radius, with their rest overlap u0 (< 0, the gap) stored, so that a bond
//     starts unstressed and fn = kn (overlap - u0) while it holds (YADE JCFpm's
//     interaction radius);
//   * the flat joint (Potyondy 2012, in 2D): the bond an interface of half-width
//     fj_radius min(ri, rj) split into N elements at s_e = -h + (e + 1/2) 2h/N along the
//     tangent. Each element has normal and shear stiffness kn/N, ks/N, opening
//     overlap - u0 + theta s_e (theta: the relative rotation of j against i since the
//     bond), tensile and shear strengths Cn/N, Cs/N, and the pair's bond rule applied to
//     it alone (pfc/law1: an element lost in shear then slides; law2/law3: held at its
//     limit); a broken element carries compression and Coulomb friction, no tension. The
//     contact's force is the elements' sum and its moment M = sum fn_e s_e, so that a
//     partly broken contact still resists rotation. The bond is lost when its last element
//     breaks; the interface is dropped when, with no element bonded, every element is
//     open, and the pair is then an ordinary contact of the law;
//   * the bond's strength radius: bond_radius R replaces min(ri, rj) in Cn = an R,
//     Cs = as R (the paper's "C_n = a_n D_min / 2" read with the sample's D_min).
// The moment M acts on i and -M on j (M > 0 when j turns faster than i: it drags i along
// and holds j back).
// Per contact, such a law keeps a row of ContactList::ext (ExtSlot) and a moment
// (ContactList::moment); a model none of whose laws is extended has neither and runs the
// pair kernels of pair_kernel.h alone.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "claydem/contact/laws.h"

namespace claydem::contact {

// Layout of a contact's row of extended state (ContactList::ext, ext_stride doubles). The
// contact's moment (the rolling spring's, or the flat joint's sum fn_e s_e, on i, N m/m)
// is kept apart, in ContactList::moment (one contiguous array for the vector kernel).
enum ExtSlot : int {
  kExtRest = 0,     // the bond's rest overlap u0 (0, or the gap it was installed across)
  kExtTheta = 1,    // flat joint: relative rotation theta_j - theta_i since the bond, rad
  kExtMask = 2,     // flat joint: bonded elements (bit e) and kFjActive, as an exact integer
  kExtOpening = 3,  // flat joint: overlap - u0 at the last force pass (for its energy), m
  kExtElements = 4  // flat joint: the elements' shear forces, N/m (N of them)
};
constexpr uint32_t kFjActive = 1u << 30;  // the interface exists (bonded once, touching)
constexpr int kMaxFjElements = 16;

inline int ext_stride_for(int max_fj_elements) {
  return kExtElements + max_fj_elements;
}
inline uint32_t ext_mask(const double* row) {
  return static_cast<uint32_t>(row[kExtMask]);
}
inline void set_ext_mask(double* row, uint32_t m) {
  row[kExtMask] = static_cast<double>(m);
}

// Position of element e of n along the tangent, h the half-width.
inline double fj_position(double h, int n, int e) {
  return -h + (e + 0.5) * (2.0 * h / n);
}

struct ExtResult {
  LawResult law;        // as apply_law's (fn applied, fn elastic, slip, viscous, released)
  double moment = 0.0;  // on i (j gets -moment)
};

// Rolling spring energy of a contact's moment m (J/m).
inline double rolling_energy(const PairLaw& L, double rroll, double m) {
  const double kr = L.rolling_stiffness * L.kn * rroll * rroll;
  return kr > 0.0 ? 0.5 * m * m / kr : 0.0;
}

// Spring energy of an active flat joint (J/m): its elements' normal and shear springs, at
// the last force pass.
inline double flat_joint_energy(const PairLaw& L, double rmin, const double* row) {
  const int n = L.fj_elements;
  const double kne = L.kn / n, kse = L.ks / n, h = L.fj_radius * rmin;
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

// The flat joint of an active interface (row's kFjActive set). Arguments as apply_law's,
// plus domega = omega_j - omega_i, the row and the contact's moment; fs and flags are
// updated as apply_law does (fs: the elements' shear sum; kBonded cleared with an event
// when the last element breaks).
inline ExtResult flat_joint(const PairLaw& L, double overlap, double closing, double vs,
                            double domega, double dt, double m_eff, double rmin, double rbond,
                            double& fs, uint8_t& flags, double* row, double& moment_out) {
  const int n = L.fj_elements;
  const double kne = L.kn / n, kse = L.ks / n, h = L.fj_radius * rmin;
  const double cne = L.an * rbond / n, cse = L.as * rbond / n;
  const bool max_form = L.rule == BondRule::kPfc || L.rule == BondRule::kLaw2;
  const bool breaks = L.rule == BondRule::kPfc || L.rule == BondRule::kLaw1;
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
    // the work past a limit, as the rolling spring's (the leapfrog's own balance)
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
    flags = static_cast<uint8_t>((flags & ~kBonded) | (last_tensile ? kEventTensile : kEventShear));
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

// The law of an extended pair on a contact: the flat joint while its interface is active,
// else apply_law() on the overlap less the bond's rest overlap, with the bond's strength
// radius, and the rolling spring where the law has one. rmin = min(ri, rj), rroll =
// ri rj / (ri + rj), domega = omega_j - omega_i.
inline ExtResult apply_extended(const PairLaw& L, double overlap, double closing, double vs,
                                double domega, double dt, double m_eff, double rmin, double rroll,
                                double& fs, uint8_t& flags, double* row, double& moment) {
  const double rbond = L.bond_radius > 0.0 ? L.bond_radius : rmin;
  if (L.fj_elements > 0 && (ext_mask(row) & kFjActive))
    return flat_joint(L, overlap, closing, vs, domega, dt, m_eff, rmin, rbond, fs, flags, row,
                      moment);
  const bool bonded = flags & kBonded;
  const double ov = bonded ? overlap - row[kExtRest] : overlap;
  ExtResult r;
  r.law = apply_law(L, ov, closing, vs, dt, m_eff, rbond, fs, flags);
  if (!(flags & kBonded)) row[kExtRest] = 0.0;
  double m = moment;
  if (L.rolling_mu > 0.0) {
    const bool bonded_now = flags & kBonded;
    const bool on =
        (flags & (kTouching | kBonded)) && (L.rolling_on == RollingOn::kAll || !bonded_now);
    const double kr = L.rolling_stiffness * L.kn * rroll * rroll;
    if (on && kr > 0.0) {
      const double m0 = m;
      m += kr * domega * dt;
      // an intact bond adds its tensile strength to the compression that holds the moment
      const double hold = r.law.fn_elastic + (bonded_now ? L.an * rbond : 0.0);
      const double limit = L.rolling_mu * rroll * std::max(hold, 0.0);
      if (std::abs(m) > limit) {
        // dissipated: the work of the last rotation on the spring, m0 dtheta, less the
        // change of its energy (the leapfrog's own balance: at a steady limit, limit dtheta)
        const double held = sign_of(m) * limit;
        r.law.slip_work += (m0 * m - 0.5 * m0 * m0 - 0.5 * held * held) / kr;
        m = held;
      }
    } else if (m != 0.0) {  // the spring lost with its contact (or with its bond's start)
      r.law.released += kr > 0.0 ? 0.5 * m * m / kr + m * domega * dt : 0.0;
      m = 0.0;
    }
  } else {
    m = 0.0;
  }
  moment = m;
  r.moment = m;
  return r;
}

// A contact's row with i and j swapped (the particles reordered): the moment and the
// rotation change sign, the elements' order reverses along the reversed tangent (their
// shear forces, like fs, keep theirs).
inline void swap_ext_row(double* row, int n_elements, double& moment) {
  moment = -moment;
  row[kExtTheta] = -row[kExtTheta];
  const uint32_t m = ext_mask(row);
  uint32_t r = m & kFjActive;
  for (int e = 0; e < n_elements; ++e)
    if (m & (1u << e)) r |= 1u << (n_elements - 1 - e);
  set_ext_mask(row, r);
  std::reverse(row + kExtElements, row + kExtElements + n_elements);
}

}  // namespace claydem::contact
