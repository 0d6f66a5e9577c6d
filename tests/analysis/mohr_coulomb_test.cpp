// The Mohr-Coulomb fit recovers C and phi from synthetic circles.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "claydem/analysis/mohr_coulomb.h"

namespace claydem {
namespace {

std::vector<analysis::MohrCircle> circles(double C, double phi_deg,
                                          std::initializer_list<double> s3s) {
  const double phi = phi_deg * std::numbers::pi / 180.0, s = std::sin(phi);
  std::vector<analysis::MohrCircle> out;
  for (double s3 : s3s)  // s1 = s3 (1 + sin)/(1 - sin) + 2 C cos/(1 - sin)
    out.push_back({s3, s3 * (1 + s) / (1 - s) + 2 * C * std::cos(phi) / (1 - s)});
  return out;
}

TEST(MohrCoulomb, RecoversCohesionAndFrictionExactly) {
  for (const auto& [C, phi] : {std::pair{80e3, 3.0}, std::pair{0.0, 31.0}, std::pair{5e3, 45.0}}) {
    const auto f = analysis::fit_mohr_coulomb(circles(C, phi, {25e3, 50e3, 100e3, 200e3}));
    EXPECT_NEAR(f.cohesion_Pa, C, 1e-6 * (C + 1e3));
    EXPECT_NEAR(f.friction_angle_deg, phi, 1e-9);
    EXPECT_LT(f.rms_residual_Pa, 1e-6);
  }
}

TEST(MohrCoulomb, CirclesOffTheEnvelopeGiveAResidual) {
  auto c = circles(10e3, 30.0, {50e3, 100e3, 150e3});
  c[1].s1 *= 1.1;
  const auto f = analysis::fit_mohr_coulomb(c);
  EXPECT_GT(f.rms_residual_Pa, 1e3);
}

TEST(MohrCoulomb, RejectsDegenerateInput) {
  EXPECT_THROW(analysis::fit_mohr_coulomb({{1e5, 2e5}}), std::invalid_argument);
  EXPECT_THROW(analysis::fit_mohr_coulomb({{1e5, 2e5}, {1e5, 2e5}}), std::invalid_argument);
}

}  // namespace
}  // namespace claydem
