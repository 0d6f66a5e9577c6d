// claydem::analysis hydraulic aperture -- from the mechanical gap of a crack to the aperture
// the cubic law is given (docs/cap_cover.md, "Barrier tightness").
//
//   a_h = min(ratio * gap, max) / (1 + sigma_n / closure)
//
// ratio and max: the measured hydraulic apertures of fractured clay are far below the
// visible widths (McKay, Cherry & Gillham 1993: 1-43 micrometres back-calculated with the
// cubic law); max = 0 leaves the aperture uncapped (the [cap_cover] key allows up to 1 mm,
// about where the cubic law's laminar flow ends). The last factor is the hyperbolic
// normal closure of Barton-Bandis with the largest closure equal to the aperture itself
// (closure = K_ni a, Pa): a crack under a compressive normal stress sigma_n closes
// gradually; closure = 0 turns it off. sigma_n (compression positive) is the stress of the
// clay around the crack resolved on its normal.
#pragma once
#include <algorithm>

namespace claydem::analysis {

// Water at 20 degC and standard gravity.
inline constexpr double kWaterDensity_kg_per_m3 = 998.2;
inline constexpr double kWaterViscosity_Pa_s = 1.002e-3;
inline constexpr double kGravity_m_per_s2 = 9.81;

// Transmissivity of a parallel-plate channel of aperture a (m): rho_w g a^3 / (12 mu_w), m^2/s.
inline double cubic_law_transmissivity(double a) {
  return kWaterDensity_kg_per_m3 * kGravity_m_per_s2 * a * a * a / (12.0 * kWaterViscosity_Pa_s);
}

struct HydraulicApertureLaw {
  double ratio = 1.0;            // a_h / gap
  double max_m = 43e-6;          // cap, m (0: none)
  double closure_stress_Pa = 0;  // Barton-Bandis K_ni a, Pa (0: no closure)

  double operator()(double gap_m, double normal_stress_Pa) const {
    if (!(gap_m > 0.0)) return 0.0;
    double a = ratio * gap_m;
    if (max_m > 0.0) a = std::min(a, max_m);
    if (closure_stress_Pa > 0.0 && normal_stress_Pa > 0.0)
      a /= 1.0 + normal_stress_Pa / closure_stress_Pa;
    return a;
  }
};

}  // namespace claydem::analysis
