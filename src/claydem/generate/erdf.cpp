#include "claydem/generate/erdf.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

#include "claydem/step/simulation.h"

namespace claydem::generate {

namespace {

using core::DiscShape;
using core::Vec2;

struct Shape {  // at unit scale, centred on its centroid
  std::vector<DiscShape> discs;
  double area;
  double bound;  // radius of a circle about the centroid containing the shape
};

std::string num(double v) {
  std::ostringstream s;
  s.precision(5);
  s << v;
  return s.str();
}

std::vector<Shape> draw_shapes(const ErdfSpec& sp, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Shape> out;
  out.reserve(sp.count);
  if (!sp.clusters) {
    for (int64_t k = 0; k < sp.count; ++k) {
      const double r = 0.5 * (1.0 + (sp.diameter_ratio - 1.0) * u(rng));
      out.push_back({{{{0.0, 0.0}, r}}, std::numbers::pi * r * r, r});
    }
    return out;
  }
  // Exactly half big clusters, half small, in random order.
  std::vector<char> big(sp.count, 0);
  for (int64_t k = 0; k < sp.count / 2; ++k) big[k] = 1;
  std::shuffle(big.begin(), big.end(), rng);
  for (int64_t k = 0; k < sp.count; ++k) {
    const double R1 = 0.5 * (big[k] ? sp.cluster_size_ratio : 1.0);
    const double R2 = sp.cluster_ratio * R1;
    const double ang = 2.0 * std::numbers::pi * u(rng);
    const Vec2 e{std::cos(ang), std::sin(ang)};
    std::vector<DiscShape> d = {{{0.0, 0.0}, R1}, {(R1 + R2) * e, R2}};
    const core::AreaProps ap = core::union_of_discs(d);
    double bound = 0.0;
    for (auto& x : d) {
      x.centre = x.centre - ap.centroid;
      bound = std::max(bound, core::norm(x.centre) + x.r);
    }
    out.push_back({d, ap.area, bound});
  }
  return out;
}

// Random sequential placement of the bounding circles at scale s; false if it jams.
bool place(const std::vector<Shape>& shapes, double s, Vec2 lo, Vec2 hi, std::mt19937_64& rng,
           std::vector<Vec2>& centres) {
  double bmax = 0.0;
  for (const auto& sh : shapes) bmax = std::max(bmax, sh.bound * s);
  const double h = 2.0 * bmax;
  const int nx = std::max(1, static_cast<int>((hi.x - lo.x) / h));
  const int ny = std::max(1, static_cast<int>((hi.y - lo.y) / h));
  std::vector<std::vector<int>> grid(static_cast<size_t>(nx) * ny);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  centres.assign(shapes.size(), {});
  auto cell = [&](Vec2 c) {
    const int cx = std::clamp(static_cast<int>((c.x - lo.x) / (hi.x - lo.x) * nx), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>((c.y - lo.y) / (hi.y - lo.y) * ny), 0, ny - 1);
    return std::pair{cx, cy};
  };
  // Place the biggest first: far fewer rejections.
  std::vector<size_t> order(shapes.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return shapes[a].bound > shapes[b].bound; });
  for (size_t k : order) {
    const double b = shapes[k].bound * s;
    if (hi.x - lo.x <= 2 * b || hi.y - lo.y <= 2 * b) return false;
    bool ok = false;
    for (int attempt = 0; attempt < 2000 && !ok; ++attempt) {
      const Vec2 c{lo.x + b + (hi.x - lo.x - 2 * b) * u(rng),
                   lo.y + b + (hi.y - lo.y - 2 * b) * u(rng)};
      const auto [cx, cy] = cell(c);
      ok = true;
      const int reach = 1 + static_cast<int>(std::ceil(b / h));
      for (int yy = std::max(0, cy - reach); yy <= std::min(ny - 1, cy + reach) && ok; ++yy)
        for (int xx = std::max(0, cx - reach); xx <= std::min(nx - 1, cx + reach) && ok; ++xx)
          for (int other : grid[static_cast<size_t>(yy) * nx + xx]) {
            const double d = shapes[other].bound * s + b;
            if (core::norm2(centres[other] - c) < d * d) {
              ok = false;
              break;
            }
          }
      if (ok) {
        centres[k] = c;
        grid[static_cast<size_t>(cy) * nx + cx].push_back(static_cast<int>(k));
      }
    }
    if (!ok) return false;
  }
  return true;
}

double wall_pressure(const step::Simulation& sim, double W, double H) {
  // walls 0..3: bottom, top, left, right (normals inward)
  auto fn = [&](int k) {
    return std::max(0.0, -core::dot(sim.walls[k].force, sim.walls[k].normal));
  };
  const double sy = 0.5 * (fn(0) + fn(1)) / W, sx = 0.5 * (fn(2) + fn(3)) / H;
  return 0.5 * (sx + sy);
}

// Throws ErdfError for a spec outside the ranges the generation accepts.
void check_spec(const ErdfSpec& sp) {
  if (sp.count <= 0) throw ErdfError("ERDF: count must be > 0");
  if (!(sp.hi.x > sp.lo.x && sp.hi.y > sp.lo.y)) throw ErdfError("ERDF: empty box");
  if (!(sp.porosity > 0.0 && sp.porosity < 1.0))
    throw ErdfError("ERDF: porosity " + num(sp.porosity) + " outside (0, 1)");
  if (!(sp.porosity_tolerance >= 0.0 && sp.porosity_tolerance < sp.porosity))
    throw ErdfError("ERDF: porosity tolerance " + num(sp.porosity_tolerance) +
                    " outside [0, porosity)");
  if (!(sp.timestep_safety > 0.0 && sp.timestep_safety <= 1.0))
    throw ErdfError("ERDF: timestep safety " + num(sp.timestep_safety) + " outside (0, 1]");
}

// The drawn shapes and their first placement.
struct Packing {
  std::vector<Shape> shapes;
  std::vector<Vec2> centres;
  double s_target = 0.0;  // the scale of the target porosity
  double s = 0.0;         // the scale now
};

// The shapes drawn and placed at a reduced size: start at 60 % of the final radii (solid
// fraction 0.36 of the target) and shrink until random placement succeeds.
Packing initial_packing(const ErdfSpec& sp, std::mt19937_64& rng) {
  const double W = sp.hi.x - sp.lo.x, H = sp.hi.y - sp.lo.y;
  Packing pk;
  pk.shapes = draw_shapes(sp, rng);
  double a1 = 0.0;
  for (const auto& s : pk.shapes) a1 += s.area;
  pk.s_target = std::sqrt((1.0 - sp.porosity) * W * H / a1);
  pk.s = 0.6 * pk.s_target;
  while (!place(pk.shapes, pk.s, sp.lo, sp.hi, rng, pk.centres)) {
    pk.s *= 0.85;
    if (pk.s < 1e-3 * pk.s_target) throw ErdfError("ERDF: cannot place the particles in the box");
  }
  return pk;
}

// The sample's engine: its contact laws, the placed particles, the four frictionless walls
// and the settings of the growth.
void set_up_sample(step::Simulation& sim, const ErdfSpec& sp, const Packing& pk,
                   const core::Material& mat, const contact::PairLaw& law) {
  const std::vector<Shape>& shapes = pk.shapes;
  const std::vector<Vec2>& centres = pk.centres;
  const double s = pk.s;
  sim.materials = {mat, {"erdf_wall", mat.density, mat.kn, mat.ks, 0.0}};
  sim.default_laws();
  // the sample's own contact: the law's stiffnesses and friction, no bond, no damping and
  // none of the extended terms (every contact model of a material gets the same sample)
  sim.law(0, 0) = contact::PairLaw{};
  sim.law(0, 0).kn = law.kn;
  sim.law(0, 0).ks = law.ks;
  sim.law(0, 0).mu = law.mu;
  for (auto* L : {&sim.law(0, 1), &sim.law(1, 0)}) {
    L->kn = law.kn;
    L->ks = law.ks;
    L->mu = 0.0;
  }
  sim.law(1, 1) = sim.law(0, 1);
  for (size_t k = 0; k < shapes.size(); ++k) {
    if (!sp.clusters) {
      sim.particles.add_disc(centres[k].x, centres[k].y, shapes[k].discs[0].r * s, mat.density, 0);
      continue;
    }
    std::vector<DiscShape> d = shapes[k].discs;
    for (auto& x : d) {
      x.centre = centres[k] + s * x.centre;
      x.r *= s;
    }
    sim.add_cluster(d, mat.density, 0);
  }
  sim.walls = {core::line_wall("bottom", sp.lo, {0, 1}, 1),
               core::line_wall("top", {sp.lo.x, sp.hi.y}, {0, -1}, 1),
               core::line_wall("left", sp.lo, {1, 0}, 1),
               core::line_wall("right", {sp.hi.x, sp.lo.y}, {-1, 0}, 1)};
  sim.settings.gravity = {0.0, 0.0};
  sim.settings.local_damping = 0.7;
  double rmin = 1e300;
  for (double r : sim.particles.r) rmin = std::min(rmin, r);
  sim.settings.skin = 0.5 * rmin * pk.s_target / s;  // half the final smallest radius
  sim.settings.dt = sim.estimate_timestep(sp.timestep_safety);
}

// The clusters in the order they were made (the engine sorts its clusters by cell): the
// first member of each has the particle id of its creation order. Sums over clusters go in
// this order, so that they do not depend on the engine's storage order.
std::vector<int32_t> creation_order(const step::Simulation& sim) {
  const auto& p = sim.particles;
  const auto& cl = sim.clusters;
  std::vector<int32_t> made(cl.size());
  std::iota(made.begin(), made.end(), 0);
  std::sort(made.begin(), made.end(), [&](int32_t a, int32_t b) {
    return p.id[cl.member_particle[cl.first[a]]] < p.id[cl.member_particle[cl.first[b]]];
  });
  return made;
}

// Porosity is measured as PFC does, inside a window away from the walls (a band of one
// largest diameter along each wall is excluded: the packing is looser against a flat
// wall), from the exact area of each disc inside the window.
struct PorosityWindow {
  Vec2 lo, hi;
  double area;
  bool clusters;
  double density;  // of the particles' material

  // Area of a disc inside the window: the disc minus its segments beyond each edge (a disc
  // reaching past two edges at a corner is rare with this margin; its corner piece is not
  // added back, and the result is clamped at zero).
  double clipped(double x, double y, double r) const {
    double a = std::numbers::pi * r * r;
    for (const double d : {x - lo.x, hi.x - x, y - lo.y, hi.y - y})
      if (d < r) a -= core::disc_segment(r, d).area;
    return std::max(0.0, a);
  }
  // The sample's porosity inside the window.
  double porosity(const step::Simulation& sim) const {
    double solid = 0.0;
    const auto& p = sim.particles;
    if (!clusters) {
      for (size_t i = 0; i < p.size(); ++i) solid += clipped(p.x[i], p.y[i], p.r[i]);
    } else {
      const auto& cl = sim.clusters;
      for (const int32_t b : creation_order(sim)) {
        double in = 0.0, all = 0.0;
        for (int32_t m = cl.first[b]; m < cl.first[b] + cl.count[b]; ++m) {
          const int32_t i = cl.member_particle[m];
          in += clipped(p.x[i], p.y[i], p.r[i]);
          all += std::numbers::pi * p.r[i] * p.r[i];
        }
        solid += cl.mass[b] / density * in / all;  // union area x fraction inside
      }
    }
    return 1.0 - solid / area;
  }
};

// The window of the porosity: the box less a margin of one largest final diameter (at most
// a quarter of the box's smaller side).
PorosityWindow porosity_window(const ErdfSpec& sp, const Packing& pk, double density) {
  const double W = sp.hi.x - sp.lo.x, H = sp.hi.y - sp.lo.y;
  double bmax = 0.0;
  for (const auto& sh : pk.shapes) bmax = std::max(bmax, sh.bound);
  const double margin = std::min(2.0 * bmax * pk.s_target, 0.25 * std::min(W, H));
  const Vec2 wlo{sp.lo.x + margin, sp.lo.y + margin}, whi{sp.hi.x - margin, sp.hi.y - margin};
  const double warea = (whi.x - wlo.x) * (whi.y - wlo.y);
  return {wlo, whi, warea, sp.clusters, density};
}

// The expansion phase: cycles of growth under the small stress, or of friction decrease
// while the packing is jammed, until the window's porosity reaches the target.
void expand(step::Simulation& sim, const ErdfSpec& sp, const contact::PairLaw& law,
            const PorosityWindow& window, Packing& pk, ErdfResult& res) {
  const double W = sp.hi.x - sp.lo.x, H = sp.hi.y - sp.lo.y;
  double mu = law.mu;
  res.lowest_mu = mu;
  int jammed_at_min = 0;
  auto last = std::chrono::steady_clock::now();
  double n_now = window.porosity(sim);
  for (;;) {
    if (sim.step_count > sp.max_steps)
      throw ErdfError("ERDF: target porosity " + num(sp.porosity) + " not reached in " +
                      std::to_string(sp.max_steps) + " steps (porosity " + num(n_now) + ")");
    sim.run(sp.steps_per_cycle);
    const double p = wall_pressure(sim, W, H);
    n_now = window.porosity(sim);
    if (sp.progress && std::chrono::steady_clock::now() - last > std::chrono::seconds(1)) {
      last = std::chrono::steady_clock::now();
      sp.progress(sim.step_count, n_now, mu);
    }
    // (The last growth aims at the target, but the window's edges clip the discs that
    // grow across them, so the porosity measured after it is often a few 1e-6 above
    // the target; each later growth closes a fraction of that gap, and the approach can
    // take thousands of steps. A tolerance ends it.)
    if (n_now <= sp.porosity + sp.porosity_tolerance) break;
    if (p < sp.stress_Pa) {
      // grow; the last growth lands on the target (solid area scales as f^2)
      const double f = std::min(1.0 + sp.growth_per_cycle * (1.0 - p / sp.stress_Pa),
                                std::sqrt((1.0 - sp.porosity) / (1.0 - n_now)) * (1.0 + 1e-12));
      sim.rescale(f);
      pk.s *= f;
      sim.settings.dt = sim.estimate_timestep(sp.timestep_safety);
      jammed_at_min = 0;
    } else if (mu > sp.mu_min) {
      mu *= 1.0 - sp.friction_decrease;
      sim.law(0, 0).mu = mu;
      res.lowest_mu = std::min(res.lowest_mu, mu);
    } else if (++jammed_at_min > 200) {
      throw ErdfError("ERDF: target porosity " + num(sp.porosity) +
                      " is not reachable with this size distribution: the packing jams at "
                      "porosity " +
                      num(n_now) + " under " + num(sp.stress_Pa) + " Pa even with friction " +
                      num(mu) +
                      " (raise the porosity, widen the size distribution or raise stress_Pa)");
    }
  }
}

// The stabilisation: until static (ratio below stable_ratio), or without contacts (a loose
// sample that no longer touches itself is static too), or for at most stabilise_steps.
// The unbalanced-force ratio reached.
double stabilise(step::Simulation& sim, const ErdfSpec& sp) {
  double ratio = sim.unbalanced_ratio();  // (that of the last growth cycle, if no steps)
  const int64_t stab_end = sim.step_count + sp.stabilise_steps;
  while (sim.step_count < stab_end) {
    sim.run(std::min<int64_t>(100, stab_end - sim.step_count));
    ratio = sim.unbalanced_ratio();
    if (ratio < sp.stable_ratio) break;
  }
  return ratio;
}

// The sample's discs (by id) or clusters (in creation order) and their diameter range
// into res.
void collect_sample(const step::Simulation& sim, bool clusters, ErdfResult& res) {
  const auto& p = sim.particles;
  std::vector<int32_t> at(p.size());
  for (size_t i = 0; i < p.size(); ++i) at[p.id[i]] = static_cast<int32_t>(i);
  res.d_min = 1e300;
  res.d_max = 0.0;
  if (!clusters) {
    for (size_t k = 0; k < p.size(); ++k) {
      const int32_t i = at[k];
      res.discs.push_back({{p.x[i], p.y[i]}, p.r[i]});
      res.d_min = std::min(res.d_min, 2 * p.r[i]);
      res.d_max = std::max(res.d_max, 2 * p.r[i]);
    }
  } else {
    const auto& cl = sim.clusters;
    for (const int32_t b : creation_order(sim)) {
      std::vector<DiscShape> d;
      for (int32_t m = cl.first[b]; m < cl.first[b] + cl.count[b]; ++m) {
        const int32_t i = cl.member_particle[m];
        d.push_back({{p.x[i], p.y[i]}, p.r[i]});
      }
      res.d_min = std::min(res.d_min, 2 * d[0].r);
      res.d_max = std::max(res.d_max, 2 * d[0].r);
      res.clusters.push_back(d);
    }
  }
}

}  // namespace

double porosity_in_box(const ErdfResult& r, Vec2 lo, Vec2 hi) {
  double solid = 0.0;
  for (const auto& d : r.discs) solid += std::numbers::pi * d.r * d.r;
  for (const auto& c : r.clusters) solid += core::union_of_discs(c).area;
  return 1.0 - solid / ((hi.x - lo.x) * (hi.y - lo.y));
}

ErdfResult erdf(const ErdfSpec& sp, const core::Material& mat, const contact::PairLaw& law) {
  check_spec(sp);
  const double W = sp.hi.x - sp.lo.x, H = sp.hi.y - sp.lo.y;
  std::mt19937_64 rng(sp.seed);
  Packing pk = initial_packing(sp, rng);
  step::Simulation sim;
  set_up_sample(sim, sp, pk, mat, law);
  const PorosityWindow window = porosity_window(sp, pk, mat.density);
  ErdfResult res;
  expand(sim, sp, law, window, pk, res);
  // Radii frozen: restore the friction and stabilise.
  sim.law(0, 0).mu = law.mu;
  res.unbalanced_ratio = stabilise(sim, sp);
  res.final_stress_Pa = wall_pressure(sim, W, H);
  res.steps = sim.step_count;
  collect_sample(sim, sp.clusters, res);
  res.porosity = window.porosity(sim);
  res.porosity_whole_box = porosity_in_box(res, sp.lo, sp.hi);
  return res;
}

}  // namespace claydem::generate
