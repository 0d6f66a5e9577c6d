#include "claydem/io/scenario_checks.h"

#include <sstream>

#include <algorithm>
#include <cmath>
#include <string>

#include "claydem/contact/neighbours.h"
#include "claydem/io/toml_section.h"

namespace claydem::io {

using namespace toml_read;

void check_overlaps(const scenario::Scenario& sc) {
  // Discs overlapping by more than half the smaller radius are almost surely a mistake
  // (a duplicated row, wrong units): they would explode at the first step.
  core::Particles p;
  std::vector<std::string> origin;
  for (const auto& d : sc.discs) {
    p.add_disc(d.x, d.y, d.r, 1.0, 0);
    origin.push_back(d.origin);
  }
  for (size_t c = 0; c < sc.clusters.size(); ++c)
    for (size_t k = 0; k < sc.clusters[c].r.size(); ++k) {
      const size_t i =
          p.add_disc(sc.clusters[c].x[k], sc.clusters[c].y[k], sc.clusters[c].r[k], 1.0, 0);
      p.body[i] = static_cast<int32_t>(c);
      origin.push_back(sc.file + ": cluster[" + std::to_string(c) + "]");
    }
  contact::NeighbourFinder f;
  std::vector<int32_t> pi, pj;
  f.build(p, 0.0, pi, pj);
  for (size_t k = 0; k < pi.size(); ++k) {
    const int32_t i = pi[k], j = pj[k];
    const double d = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]);
    const double ov = p.r[i] + p.r[j] - d;
    const double allowed = 0.5 * std::min(p.r[i], p.r[j]);
    if (ov > allowed * (1.0 + 1e-9))
      throw InputError(origin[j] + " at (" + fmt(p.x[j]) + ", " + fmt(p.y[j]) + "), r " +
                       fmt(p.r[j]) + " m, overlaps " + origin[i] + " at (" + fmt(p.x[i]) + ", " +
                       fmt(p.y[i]) + "), r " + fmt(p.r[i]) + " m, by " + fmt(ov) +
                       " m; allowed overlap: up to half the smaller radius, " + fmt(allowed) +
                       " m (duplicate definition?)");
  }
}

// Does a disc at c (radius r) moving along the unit direction u meet a wall? A line wall
// that faces against u holds everything on its side; a segment holds the disc when it
// crosses the strip of half-width r swept ahead of the disc.
namespace {
bool held_by_a_wall(const std::vector<core::Wall>& walls, core::Vec2 c, double r, core::Vec2 u) {
  using core::dot;
  const core::Vec2 v{-u.y, u.x};
  const double w = r + 1e-9 * (1.0 + std::abs(c.x) + std::abs(c.y));
  for (const auto& wall : walls) {
    if (wall.kind == core::WallKind::kLine) {
      if (dot(wall.normal, u) < 0.0 && dot(c - wall.p0, wall.normal) >= -w) return true;
      continue;
    }
    const double sa = dot(wall.p0 - c, v), sb = dot(wall.p1 - c, v);
    const double ta = dot(wall.p0 - c, u), tb = dot(wall.p1 - c, u);
    // the part of the segment (parameter l in [0, 1]) with |s(l)| <= w
    double l0 = 0.0, l1 = 1.0;
    if (sa == sb) {
      if (std::abs(sa) > w) continue;
    } else {
      double la = (-w - sa) / (sb - sa), lb = (w - sa) / (sb - sa);
      if (la > lb) std::swap(la, lb);
      l0 = std::max(l0, la);
      l1 = std::min(l1, lb);
      if (l0 > l1) continue;
    }
    if (std::max(ta + l0 * (tb - ta), ta + l1 * (tb - ta)) > -w) return true;
  }
  return false;
}

// Under gravity, every particle (and every point of an ERDF box) must have a wall ahead
// of it in the direction of gravity: otherwise it falls for ever (walls that do not close
// the sample), which the run would only find out when the particle leaves the model.
}  // namespace

void check_supported(const scenario::Scenario& sc) {
  const double g = std::hypot(sc.gravity.x, sc.gravity.y);
  if (g == 0.0 || sc.lab.enabled) return;
  const core::Vec2 u{sc.gravity.x / g, sc.gravity.y / g};
  std::ostringstream gravity_text;  // (a stream: GCC 12 warns falsely on the concatenation)
  gravity_text << "[" << fmt(sc.gravity.x) << ", " << fmt(sc.gravity.y) << "]";
  const std::string gravity = gravity_text.str();
  const std::string advice =
      "; add a [[wall]] under it, or set [simulation] gravity_m_per_s2 = "
      "[0, 0] (walls that do not close the sample)";
  for (const auto& d : sc.discs)
    if (!held_by_a_wall(sc.walls, {d.x, d.y}, d.r, u))
      throw InputError(d.origin + " at (" + fmt(d.x) + ", " + fmt(d.y) +
                       ") m meets no wall when it falls along gravity_m_per_s2 = " + gravity +
                       advice);
  for (size_t c = 0; c < sc.clusters.size(); ++c)
    for (size_t k = 0; k < sc.clusters[c].r.size(); ++k)
      if (!held_by_a_wall(sc.walls, {sc.clusters[c].x[k], sc.clusters[c].y[k]}, sc.clusters[c].r[k],
                          u))
        throw InputError(sc.file + ": cluster[" + std::to_string(c) + "] at (" +
                         fmt(sc.clusters[c].x[k]) + ", " + fmt(sc.clusters[c].y[k]) +
                         ") m meets no wall when it falls along gravity_m_per_s2 = " + gravity +
                         advice);
  for (const auto& e : sc.erdf) {
    const core::Vec2 lo = e.spec.lo, hi = e.spec.hi;
    const core::Vec2 corner[4] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
    for (int side = 0; side < 4; ++side)
      for (int k = 0; k <= 64; ++k) {
        const core::Vec2 a = corner[side], b = corner[(side + 1) % 4];
        const core::Vec2 q = a + (k / 64.0) * (b - a);
        if (!held_by_a_wall(sc.walls, q, 0.0, u))
          throw InputError(e.where + ": the particles generated in its box, at (" + fmt(q.x) +
                           ", " + fmt(q.y) +
                           ") m, meet no wall when they fall along "
                           "gravity_m_per_s2 = " +
                           gravity + advice);
      }
  }
}

}  // namespace claydem::io
