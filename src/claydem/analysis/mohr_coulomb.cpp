#include "claydem/analysis/mohr_coulomb.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace claydem::analysis {

MohrCoulombFit fit_mohr_coulomb(const std::vector<MohrCircle>& circles) {
  const size_t n = circles.size();
  if (n < 2) throw std::invalid_argument("Mohr-Coulomb fit: at least two tests are needed");
  double sp = 0.0, sq = 0.0;
  for (const auto& c : circles) {
    sp += 0.5 * (c.s1 + c.s3);
    sq += 0.5 * (c.s1 - c.s3);
  }
  const double mp = sp / n, mq = sq / n;
  double spp = 0.0, spq = 0.0;
  for (const auto& c : circles) {
    const double p = 0.5 * (c.s1 + c.s3) - mp, q = 0.5 * (c.s1 - c.s3) - mq;
    spp += p * p;
    spq += p * q;
  }
  if (!(spp > 0.0))
    throw std::invalid_argument("Mohr-Coulomb fit: the tests must differ in mean stress");
  const double slope = spq / spp, intercept = mq - slope * mp;
  if (!(slope > -1.0 && slope < 1.0))
    throw std::invalid_argument("Mohr-Coulomb fit: slope outside (-1, 1), no friction angle");
  const double phi = std::asin(slope);
  MohrCoulombFit f;
  f.friction_angle_deg = phi * 180.0 / std::numbers::pi;
  f.cohesion_Pa = intercept / std::cos(phi);
  double r2 = 0.0;
  for (const auto& c : circles) {
    const double res = 0.5 * (c.s1 - c.s3) - (slope * 0.5 * (c.s1 + c.s3) + intercept);
    r2 += res * res;
  }
  f.rms_residual_Pa = std::sqrt(r2 / n);
  return f;
}

}  // namespace claydem::analysis
