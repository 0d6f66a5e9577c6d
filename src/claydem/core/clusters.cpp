#include "claydem/core/clusters.h"

#include <cmath>
#include <numbers>
#include <string>

namespace claydem::core {

SegmentProps disc_segment(double R, double a) {
  constexpr double pi = std::numbers::pi;
  if (a >= R) return {0.0, 0.0, 0.0};
  if (a <= -R) return {pi * R * R, 0.0, 0.5 * pi * R * R * R * R};
  if (a < 0.0) {
    // {x > a} = disc minus {x < a}; the latter is the mirror image of {x > -a}.
    const SegmentProps m = disc_segment(R, -a);
    return {pi * R * R - m.area, m.first_moment_x, 0.5 * pi * R * R * R * R - m.polar_moment};
  }
  const double th = std::acos(a / R);  // half angle of the chord seen from the centre
  const double s = std::sin(th), c = std::cos(th), t = std::tan(th);
  const double area = R * R * (th - s * c);
  const double first = 2.0 / 3.0 * R * R * R * s * s * s;
  // integral over |phi| < th of integral_{a/cos phi}^{R} r^3 dr dphi
  const double a4 = a * a * a * a;
  const double polar = 0.5 * R * R * R * R * th - 0.5 * a4 * (t + t * t * t / 3.0);
  return {area, first, polar};
}

AreaProps union_of_discs(const std::vector<DiscShape>& discs) {
  constexpr double pi = std::numbers::pi;
  if (discs.empty()) throw std::invalid_argument("a cluster needs at least one disc");
  // Accumulate area A, first moment S (about the origin) and polar moment J (about the
  // origin) by inclusion-exclusion: sum of discs minus sum of pairwise lenses.
  double A = 0.0, J = 0.0;
  Vec2 S;
  for (const auto& d : discs) {
    if (!(d.r > 0.0)) throw std::invalid_argument("cluster disc radius must be > 0");
    const double a = pi * d.r * d.r;
    A += a;
    S += a * d.centre;
    J += 0.5 * a * d.r * d.r + a * norm2(d.centre);
  }
  const size_t n = discs.size();
  std::vector<int> overlaps(n, 0);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const Vec2 ci = discs[i].centre, cj = discs[j].centre;
      const double Ri = discs[i].r, Rj = discs[j].r;
      const double d = norm(cj - ci);
      if (d >= Ri + Rj) continue;
      if (d <= std::abs(Ri - Rj))
        throw std::invalid_argument("cluster disc " + std::to_string(d <= Rj - Ri ? i : j) +
                                    " lies inside another disc");
      ++overlaps[i];
      ++overlaps[j];
      const Vec2 u = (1.0 / d) * (cj - ci);
      const double ai = (d * d + Ri * Ri - Rj * Rj) / (2.0 * d);  // chord from ci along u
      const double aj = d - ai;                                   // chord from cj along -u
      // Lens = part of disc i beyond the chord + part of disc j beyond it (other side).
      for (int side = 0; side < 2; ++side) {
        const double R = side == 0 ? Ri : Rj;
        const double a = side == 0 ? ai : aj;
        const Vec2 c = side == 0 ? ci : cj;
        const Vec2 dir = side == 0 ? u : -u;
        const SegmentProps sp = disc_segment(R, a);
        const Vec2 first = sp.first_moment_x * dir;  // about c
        A -= sp.area;
        S = S - (sp.area * c + first);
        // |p|^2 = |q + c|^2 = |q|^2 + 2 q.c + |c|^2
        J -= sp.polar_moment + 2.0 * dot(first, c) + sp.area * norm2(c);
      }
    }
  }
  for (size_t i = 0; i < n; ++i)
    if (overlaps[i] > 1) {
      // Inclusion-exclusion to second order is exact only if no point is in three discs;
      // check the pairwise lenses of this disc do not meet (conservative test).
      for (size_t j = 0; j < n; ++j)
        for (size_t k = j + 1; k < n; ++k) {
          if (j == i || k == i) continue;
          const auto in = [&](size_t a, size_t b) {
            return norm(discs[a].centre - discs[b].centre) < discs[a].r + discs[b].r;
          };
          if (in(i, j) && in(i, k) && in(j, k))
            throw std::invalid_argument("cluster discs " + std::to_string(i) + ", " +
                                        std::to_string(j) + ", " + std::to_string(k) +
                                        " overlap three at a time (not supported)");
        }
    }
  AreaProps p;
  p.area = A;
  p.centroid = (1.0 / A) * S;
  p.polar_moment = J - A * norm2(p.centroid);
  return p;
}

}  // namespace claydem::core
