// claydem::analysis Mohr-Coulomb fit -- cohesion and friction angle from the peak (or
// chosen-strain) stress states of a series of biaxial tests.
//
// Each test gives its principal stresses at failure (s1 >= s3, compression positive, Pa).
// A Mohr-Coulomb envelope tau = C + sigma tan(phi) tangent to every circle means, with
// p = (s1 + s3)/2 and q = (s1 - s3)/2,  q = p sin(phi) + C cos(phi).
// The fit is the least-squares line of q against p (slope sin(phi), intercept C cos(phi)),
// exact for circles that share an envelope; the residual says how far they do not.
#pragma once
#include <vector>

namespace claydem::analysis {

struct MohrCircle {
  double s3, s1;  // minor and major principal stress at failure, Pa
};

struct MohrCoulombFit {
  double cohesion_Pa = 0.0;
  double friction_angle_deg = 0.0;
  double rms_residual_Pa = 0.0;  // of q about the fitted line
};

// Needs at least two circles with different p; throws std::invalid_argument otherwise,
// or when the fitted slope is outside (-1, 1) (no real friction angle).
MohrCoulombFit fit_mohr_coulomb(const std::vector<MohrCircle>& circles);

}  // namespace claydem::analysis
