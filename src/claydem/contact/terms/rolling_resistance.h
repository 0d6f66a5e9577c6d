// claydem::contact rolling resistance -- an opt-in term of a pair law (law_term.h):
// a rolling spring on the relative rotation of the two discs (type C of Ai et al. 2011).
//   k_r = rolling_stiffness kn R_r^2, R_r = ri rj / (ri + rj);
//   M += k_r (omega_j - omega_i) dt, held at |M| <= mu_r R_r max(fn + Cn, 0), fn the
//   elastic compression, Cn the tensile strength of an intact bond (0 without one); the
//   work past the limit dissipated (the leapfrog's own balance: at a steady limit,
//   limit dtheta);
//   on every touching or bonded contact, or only on those without an intact bond
//   (rolling_contacts = "unbonded": the spring then starts from zero when a bond breaks);
//   a spring lost with its contact (or with its bond's start) releases its energy.
// M acts on i and -M on j (M > 0 when j turns faster than i). Its state is the contact's
// moment (term_row.h). The vector kernel runs it (the lane part at the end of this file,
// compiled in each vector width's namespace by pair_group.inc).
#ifndef CLAYDEM_CONTACT_TERMS_ROLLING_RESISTANCE_H
#define CLAYDEM_CONTACT_TERMS_ROLLING_RESISTANCE_H
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "claydem/contact/law_term.h"
#include "claydem/contact/linear_law.h"

namespace claydem::contact {

// Which contacts carry the rolling spring: every touching or bonded contact, or only
// those without an intact bond.
enum class RollingOn : uint8_t { kAll, kUnbonded };

struct RollingResistance {
  double friction = 0.0;   // mu_r (0: off)
  double stiffness = 1.0;  // k_r / (kn R_r^2)
  RollingOn contacts = RollingOn::kAll;

  static constexpr std::string_view kName = "rolling resistance";
  static constexpr std::string_view kOnText = "rolling_friction > 0";
  static constexpr bool kNeedsBond = false;
  // The rotations held, the contact friction sets the ratio of compressive to tensile
  // strength (docs/calibration.md, "How far each term moves Rc / Rt"): a calibration
  // steers the peak stress by mu, to first order as a proportion.
  static constexpr SteeredTarget kSteers{"peak_stress_kPa", "mu"};

  bool active() const { return friction > 0.0; }
  bool valid() const {
    return static_cast<uint8_t>(contacts) <= static_cast<uint8_t>(RollingOn::kUnbonded);
  }
  static std::span<const TermParam<RollingResistance>> params();
  static std::span<const TermField<RollingResistance>> state();

  // k_r / r^2 bound for the stable timestep (R_r < r).
  double rotational_stiffness(double kn) const { return active() ? stiffness * kn : 0.0; }

  // The spring's energy at moment m (J/m).
  double moment_energy(double kn, double rroll, double m) const {
    const double kr = stiffness * kn * rroll * rroll;
    return kr > 0.0 ? 0.5 * m * m / kr : 0.0;
  }

  // After the linear law of a contact: its moment m (in: the last step's, out: this
  // step's) from domega = omega_j - omega_i, the law's result (its slip and released
  // energy added to), the contact's flags after the law and the bond's strength radius.
  void moment_step(const LinearLaw& L, double rroll, double rbond, double domega, double dt,
                   uint8_t flags, LawResult& law, double& m) const {
    if (!active()) {
      m = 0.0;
      return;
    }
    const bool bonded_now = flags & kBonded;
    const bool on = (flags & (kTouching | kBonded)) && (contacts == RollingOn::kAll || !bonded_now);
    const double kr = stiffness * L.kn * rroll * rroll;
    if (on && kr > 0.0) {
      const double m0 = m;
      m += kr * domega * dt;
      // an intact bond adds its tensile strength to the compression that holds the moment
      const double hold = law.fn_elastic + (bonded_now ? L.an * rbond : 0.0);
      const double limit = friction * rroll * std::max(hold, 0.0);
      if (std::abs(m) > limit) {
        // dissipated: the work of the last rotation on the spring, m0 dtheta, less the
        // change of its energy (the leapfrog's own balance: at a steady limit, limit dtheta)
        const double held = sign_of(m) * limit;
        law.slip_work += (m0 * m - 0.5 * m0 * m0 - 0.5 * held * held) / kr;
        m = held;
      }
    } else if (m != 0.0) {  // the spring lost with its contact (or with its bond's start)
      law.released += kr > 0.0 ? 0.5 * m * m / kr + m * domega * dt : 0.0;
      m = 0.0;
    }
  }

  // The term's parameters per pair law, as columns for the vector kernel's lookups.
  struct Columns {
    std::vector<double> friction, stiffness;
    std::vector<uint64_t> all;  // all ones: every contact; 0: unbonded ones
    void resize(size_t n) {
      friction.resize(n);
      stiffness.resize(n);
      all.resize(n);
    }
    void set(size_t k, const RollingResistance& t) {
      friction[k] = t.friction;
      stiffness[k] = t.stiffness;
      all[k] = t.contacts == RollingOn::kAll ? ~uint64_t{0} : 0;
    }
  };
};

namespace rolling_resistance_decl {
using R = RollingResistance;
inline constexpr std::string_view kContacts[] = {"all", "unbonded"};
inline constexpr TermParam<R> kParams[] = {
    {"rolling_friction",
     ParamKind::kNumber,
     0,
     10,
     false,
     false,
     0,
     "0",
     "Rolling resistance mu_r (docs/contact_laws.md): a rolling spring whose moment is held "
     "at mu_r R_r fn, R_r = ri rj/(ri + rj); 0: none.",
     {},
     [](const R& t) { return t.friction; },
     [](R& t, double v) { t.friction = v; },
     true},
    {"rolling_stiffness",
     ParamKind::kNumber,
     0,
     1e3,
     true,
     false,
     1,
     "1",
     "Rolling stiffness k_r as a multiple of kn R_r^2, with rolling_friction > 0.",
     {},
     [](const R& t) { return t.stiffness; },
     [](R& t, double v) { t.stiffness = v; },
     true},
    {"rolling_contacts", ParamKind::kChoice, 0, 0, false, false, 0, "\"all\"",
     "Contacts with the rolling spring, with rolling_friction > 0: \"all\" (touching or "
     "bonded) or \"unbonded\" (without an intact bond: switched on when a bond breaks).",
     kContacts, [](const R& t) { return static_cast<double>(t.contacts); },
     [](R& t, double v) {  // (a value read back that is neither: invalid, see valid())
       t.contacts = static_cast<RollingOn>(v == 0.0 ? 0 : v == 1.0 ? 1 : 255);
     },
     false},
};
inline constexpr TermField<R> kState[] = {
    {"friction", kParams[0].get, kParams[0].set},
    {"stiffness", kParams[1].get, kParams[1].set},
    {"contacts", kParams[2].get, kParams[2].set},
};
}  // namespace rolling_resistance_decl

inline std::span<const TermParam<RollingResistance>> RollingResistance::params() {
  return rolling_resistance_decl::kParams;
}
inline std::span<const TermField<RollingResistance>> RollingResistance::state() {
  return rolling_resistance_decl::kState;
}

}  // namespace claydem::contact
#endif  // CLAYDEM_CONTACT_TERMS_ROLLING_RESISTANCE_H

#ifdef CLAYDEM_TERM_LANES
// The rolling spring on kLanes contacts: moment_step above, every branch a mask, each
// lane the same IEEE operations in the same order.
template <>
struct Lanes<RollingResistance> {
  V friction, stiffness;
  M all;
  CLAYDEM_SIMD static Lanes one(const RollingResistance& t) {
    return {splat(t.friction), splat(t.stiffness), mask_of(t.contacts == RollingOn::kAll)};
  }
  CLAYDEM_SIMD static Lanes gather(const RollingResistance::Columns& c, const int32_t* law) {
    return {loadj(c.friction.data(), law), loadj(c.stiffness.data(), law),
            load_masks(c.all.data(), law)};
  }
  CLAYDEM_SIMD void apply(const TermLanesIn& c, TermLanesOut& o) const {
    const V zero = splat(0.0), half = splat(0.5), one = splat(1.0), mone = splat(-1.0);
    const M has_term = gt(friction, zero);
    const M bonded_now = has_bits(c.flags, kBonded);
    const M on =
        band(band(has_term, has_bits(c.flags, kTouching | kBonded)), bor(all, mnot(bonded_now)));
    const V rroll = dvd(mul(c.ri, c.rj), add(c.ri, c.rj));
    const V kr = mul(mul(mul(stiffness, c.kn), rroll), rroll);
    const M spring = band(on, gt(kr, zero));
    const V domega = sub(c.wj, c.wi);
    const V m0 = c.moment;
    const V m1 = add(m0, mul(mul(kr, domega), splat(c.dt)));
    const V hold = add(c.fn_elastic, sel(bonded_now, mul(c.an, c.rmin), zero));
    const V limit = mul(mul(friction, rroll), sel(lt(hold, zero), zero, hold));
    const M over = band(spring, gt(vabs(m1), limit));
    const M m0_nonzero = mnot(band(le(m0, zero), le(neg(m0), zero)));
    V m_new = sel(spring, m1, sel(m0_nonzero, zero, m0));
    if (any(over)) {
      const V held = mul(sel(lt(m1, zero), mone, one), limit);
      const V w =
          dvd(sub(sub(mul(m0, m1), mul(mul(half, m0), m0)), mul(mul(half, held), held)), kr);
      o.slip = sel(over, w, zero);
      m_new = sel(over, held, m_new);
    }
    // a spring lost with its contact or its bond's start: released
    const M lost = andnot(spring, band(has_term, m0_nonzero));
    if (any(lost)) {
      const V rel = add(dvd(mul(mul(half, m0), m0), kr), mul(mul(m0, domega), splat(c.dt)));
      o.released = sel(band(lost, gt(kr, zero)), rel, zero);
    }
    o.moment = sel(band(c.live, has_term), m_new, m0);
    o.ti = sel(has_term, add(o.ti, o.moment), o.ti);
    o.tj = sel(has_term, sub(o.tj, o.moment), o.tj);
  }
};
#endif  // CLAYDEM_TERM_LANES
