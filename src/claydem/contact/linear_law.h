// claydem::contact linear law -- the linear contact and the paper's four bonded failure
// rules: the part of every pair law (laws.h) that each contact runs.
//
// A LinearLaw is a small value type chosen once per material pair (particle-particle and
// wall-particle alike); apply_law() is a pure function of the law, the contact
// geometry/kinematics of this step and the contact's history (shear force, bond state).
// No virtual calls: the failure rule is an enum, branched on per contact.
//
// Conventions (2D, unit thickness, SI):
//   overlap > 0 when the discs interpenetrate; fn > 0 is compression;
//   fs is the shear force along the contact tangent t = (-n.y, n.x), n from i to j,
//   acting on i (j receives -fs t). In 2D a scalar along the current tangent IS the old
//   shear vector rotated into the new contact plane (PFC2D's rotation step).
//   Shear increment: fs += ks * vs * dt, vs = relative tangential velocity of j w.r.t. i
//   at the contact point (spins included).
//   Bond strengths: Cn = an * Dmin/2, Cs = as * Dmin/2 with Dmin the smaller diameter of
//   the two discs (an, as in N/m; for a wall contact Dmin is the disc's diameter; walls
//   are never bonded by default).
//
// Failure rules while bonded (fn > 0 compression):
//   tension (all rules): fn < 0 and -fn > Cn  -> bond lost, forces zero this step.
//   pfc  (eq. 6):  |fs| > max(Cs, mu fn)      -> bond lost, then Coulomb friction.
//   law1 (eq. 7):  |fs| > Cs + mu fn          -> bond lost, friction kept (Coulomb).
//   law2 (eq. 8):  |fs| > max(Cs, mu fn)      -> bond kept, fs held at the limit.
//   law3 (eq. 9):  |fs| > Cs + mu fn          -> bond kept, fs held at the limit.
//   A tensile fn lowers the law1/law3 limit, never below zero.
// Unbonded: no force unless overlap > 0; |fs| <= mu fn (Coulomb).
// Normal viscous damping (optional): fd = 2 beta sqrt(m_eff Kn) * closing speed, added to
// the normal force (never making an unbonded contact attractive); the strength and
// friction tests use the elastic fn.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string_view>

namespace claydem::contact {

enum class BondRule : uint8_t { kNone, kPfc, kLaw1, kLaw2, kLaw3 };
// The rules' names in a scenario's bond_rule, in BondRule's order.
inline constexpr std::string_view kBondRuleNames[] = {"none", "pfc", "law1", "law2", "law3"};

struct LinearLaw {
  double kn = 0.0;  // contact normal stiffness, N/m (per metre of thickness)
  double ks = 0.0;  // contact shear stiffness, N/m
  double mu = 0.0;  // Coulomb friction coefficient
  BondRule rule = BondRule::kNone;
  double an = 0.0;    // normal adherence, N/m  (Cn = an * Dmin/2)
  double as = 0.0;    // shear adherence, N/m   (Cs = as * Dmin/2)
  double beta = 0.0;  // normal viscous damping, fraction of critical
  bool bondable() const { return rule != BondRule::kNone; }
  // the rule's shear limit: max(Cs, mu fn) (pfc, law2) or Cs + mu fn (law1, law3)
  bool max_form() const { return rule == BondRule::kPfc || rule == BondRule::kLaw2; }
  // whether a bond past its shear limit is lost (pfc, law1) or held at it (law2, law3)
  bool breaks_in_shear() const { return rule == BondRule::kPfc || rule == BondRule::kLaw1; }
};

// Contact flag bits.
enum ContactFlag : uint8_t {
  kBonded = 1,        // bond intact
  kWasBonded = 2,     // a bond was installed at some time (so it may be broken)
  kTouching = 4,      // carried a force in the last step
  kEventTensile = 8,  // bond broke in tension this step (cleared when the event is logged)
  kEventShear = 16,   // bond broke in shear this step
  kYielded = 32,      // bond held at its shear limit at least once (law2/law3: the
                      // plastic shear of a bond that is kept, the paper's shear damage)
};

struct LawResult {
  double fn;               // normal force applied (damping included), compression > 0
  double fn_elastic;       // Kn * overlap (may be < 0 for a bonded contact in tension)
  double slip_work;        // energy dissipated by friction slip this step, J/m
  double visc_work = 0.0;  // energy dissipated by the viscous normal damping this step, J/m
  double released = 0.0;   // elastic energy of a bond's springs lost as it breaks, J/m
};

inline double sign_of(double v) {
  return v < 0.0 ? -1.0 : 1.0;
}

// overlap m, closing speed m/s (>0 approaching), vs m/s, dt s, m_eff kg/m, rmin m.
// fs and flags are the contact's history, updated in place.
inline LawResult apply_law(const LinearLaw& L, double overlap, double closing, double vs, double dt,
                           double m_eff, double rmin, double& fs, uint8_t& flags) {
  const bool bonded = flags & kBonded;
  if (!bonded && overlap <= 0.0) {
    fs = 0.0;
    flags &= static_cast<uint8_t>(~kTouching);
    return {0.0, 0.0, 0.0};
  }
  double fn = L.kn * overlap;
  fs += L.ks * vs * dt;
  double slip = 0.0, released = 0.0;
  bool now_bonded = bonded;
  if (bonded) {
    const double cn = L.an * rmin;
    if (fn < 0.0 && -fn > cn) {
      flags = static_cast<uint8_t>((flags & ~(kBonded | kTouching)) | kEventTensile);
      const double released = 0.5 * fn * fn / L.kn + (L.ks > 0.0 ? 0.5 * fs * fs / L.ks : 0.0);
      fs = 0.0;
      return {0.0, fn, 0.0, 0.0, released};
    }
    const double cs = L.as * rmin;
    const double limit = L.max_form() ? std::max(cs, L.mu * fn) : std::max(0.0, cs + L.mu * fn);
    if (std::abs(fs) > limit) {
      if (L.breaks_in_shear()) {
        flags = static_cast<uint8_t>((flags & ~kBonded) | kEventShear);
        now_bonded = false;
      } else {
        const double held = sign_of(fs) * limit;
        slip = L.ks > 0.0 ? limit * std::abs(fs - held) / L.ks : 0.0;
        fs = held;
        flags |= kYielded;
      }
    }
  }
  if (!now_bonded) {
    if (fn <= 0.0) {  // a bond just lost in shear across a gap: free separation
      const double released =
          (L.kn > 0.0 ? 0.5 * fn * fn / L.kn : 0.0) + (L.ks > 0.0 ? 0.5 * fs * fs / L.ks : 0.0);
      fs = 0.0;
      flags &= static_cast<uint8_t>(~kTouching);
      return {0.0, fn, 0.0, 0.0, released};
    }
    const double flim = L.mu * fn;
    if (std::abs(fs) > flim) {
      const double held = sign_of(fs) * flim;
      // (also on the step a bond breaks in shear under compression: booking the drop of
      // its spring from the trial force to friction as released energy instead,
      // 0.5 (fs^2 - held^2) / ks, was tried and leaves a ten times larger balance error
      // in Energy.BrokenBondsReleaseTheirSpringEnergy: the slip estimate is the consistent one)
      slip += L.ks > 0.0 ? flim * std::abs(fs - held) / L.ks : 0.0;
      fs = held;
    }
  }
  double ftot = fn, visc = 0.0;
  if (L.beta > 0.0) {
    ftot += 2.0 * L.beta * std::sqrt(m_eff * L.kn) * closing;
    if (!now_bonded && ftot < 0.0) ftot = 0.0;
    visc = (ftot - fn) * closing * dt;  // the applied viscous force times the approach
  }
  flags |= kTouching;
  return {ftot, fn, slip, visc, released};
}

}  // namespace claydem::contact
