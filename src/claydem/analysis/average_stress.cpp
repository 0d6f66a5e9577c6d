#include "claydem/analysis/average_stress.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace claydem::analysis {

namespace {
// The closest point of a wall to p (the contact point of a disc centred at p).
core::Vec2 wall_point(const core::Wall& w, core::Vec2 p) {
  if (w.kind == core::WallKind::kLine) return p - dot(p - w.p0, w.normal) * w.normal;
  const core::Vec2 e = w.p1 - w.p0;
  const double t = std::clamp(dot(p - w.p0, e) / dot(e, e), 0.0, 1.0);
  return w.p0 + t * e;
}
}  // namespace

Stress2 window_stress(const step::Simulation& sim, core::Vec2 lo, core::Vec2 hi) {
  const auto& p = sim.particles;
  const auto& cl = sim.clusters;
  auto centroid = [&](int32_t i) -> core::Vec2 {
    const int32_t b = p.body[i];
    return b >= 0 ? core::Vec2{cl.x[b], cl.y[b]} : core::Vec2{p.x[i], p.y[i]};
  };
  auto inside = [&](core::Vec2 c) {
    return c.x >= lo.x && c.x < hi.x && c.y >= lo.y && c.y < hi.y;
  };
  Stress2 s;
  double sxx = 0.0, syy = 0.0, sxy = 0.0, syx = 0.0;
  auto add = [&](core::Vec2 arm, double fx, double fy) {
    sxx += arm.x * fx;
    syy += arm.y * fy;
    sxy += arm.x * fy;
    syx += arm.y * fx;
  };
  const auto& c = sim.contacts;
  for (size_t k = 0; k < c.size(); ++k) {
    if (!(c.flags[k] & contact::kTouching)) continue;
    const int32_t i = c.i[k], j = c.j[k];
    const core::Vec2 xi{p.x[i], p.y[i]}, xj{p.x[j], p.y[j]};
    const double d = norm(xj - xi);
    if (!(d > 0.0)) continue;
    const core::Vec2 n = (1.0 / d) * (xj - xi);
    const double overlap = p.r[i] + p.r[j] - d;
    const core::Vec2 xc = xi + (p.r[i] - 0.5 * overlap) * n;
    const core::Vec2 ci = centroid(i), cj = centroid(j);
    const double fx = c.force[k].fx, fy = c.force[k].fy;
    if (inside(ci)) add(xc - ci, fx, fy);
    if (inside(cj)) add(xc - cj, -fx, -fy);
  }
  const auto& wc = sim.wall_contacts;
  for (size_t k = 0; k < wc.size(); ++k) {
    if (!(wc.flags[k] & contact::kTouching)) continue;
    const int32_t i = wc.p[k];
    const core::Vec2 ci = centroid(i);
    if (!inside(ci)) continue;
    add(wall_point(sim.walls[wc.w[k]], {p.x[i], p.y[i]}) - ci, wc.fx[k], wc.fy[k]);
  }
  for (size_t i = 0; i < p.size(); ++i)
    if (p.body[i] < 0 && inside({p.x[i], p.y[i]})) ++s.particles;
  for (size_t b = 0; b < cl.size(); ++b)
    if (inside({cl.x[b], cl.y[b]})) ++s.particles;
  const double area = (hi.x - lo.x) * (hi.y - lo.y);
  s.xx = -sxx / area;
  s.yy = -syy / area;
  s.xy = -0.5 * (sxy + syx) / area;
  return s;
}

std::vector<Stress2> particle_stresses(const step::Simulation& sim) {
  const auto& p = sim.particles;
  const auto& c = sim.contacts;
  std::vector<Stress2> s(p.size());
  for (Stress2& t : s) t.particles = 1;
  for (size_t k = 0; k < c.size(); ++k) {
    if (!(c.flags[k] & contact::kTouching)) continue;
    const int32_t i = c.i[k], j = c.j[k];
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], d = std::hypot(dx, dy);
    if (!(d > 0.0)) continue;
    const double nx = dx / d, ny = dy / d, fx = c.force[k].fx, fy = c.force[k].fy;
    // the contact point in the middle of the overlap (or of the gap of a bond): on i an arm
    // (d + r_i - r_j) / 2 along n and the force f, on j an arm (d + r_j - r_i) / 2 along -n
    // and the force -f (the same sign of product)
    for (const int32_t q : {i, j}) {
      const double arm = 0.5 * (d + p.r[q] - p.r[q == i ? j : i]);
      const double a = arm / (std::numbers::pi * p.r[q] * p.r[q]);
      s[q].xx -= a * nx * fx;
      s[q].yy -= a * ny * fy;
      s[q].xy -= a * 0.5 * (nx * fy + ny * fx);
    }
  }
  return s;
}

}  // namespace claydem::analysis
