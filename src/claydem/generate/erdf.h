// claydem::generate::erdf -- radius expansion with friction decrease (ERDF, Chareyre &
// Villard 2003), the paper's sample generation.
//
// In a rectangular box of four frictionless walls, `count` particles (discs with diameters
// uniform in [D, ratio D], or rigid two-disc clusters D + cluster_ratio D of two sizes in
// ratio 2, 50% each) are placed at random without overlap at a reduced size, then grown:
//  * porosity = 1 - solid area / window area, measured as PFC does in a window away from
//    the walls: a band of one largest diameter along each wall is left out, since a
//    packing is looser against a flat wall (each disc counts with its area inside the
//    window; a cluster with its union area times the inside fraction of its discs);
//  * every cycle the radii grow by a factor (1 + g (1 - p/p_target)), p the mean wall
//    stress, while p < p_target (the small isotropic stress); the last growth aims at
//    the target porosity, reached when the porosity is at most target +
//    porosity_tolerance (0 by default; the window's edges make the last growths land a
//    few 1e-6 short, so the exact target can take thousands of steps);
//  * while the packing is jammed (p >= p_target) short of s_target, the inter-particle
//    friction is lowered by `friction_decrease` (5%) every cycle so the grains rearrange;
//  * at the target the radii are frozen, the friction restored, and the sample stabilised
//    until the unbalanced-force ratio falls below `stable_ratio` (at most
//    stabilise_steps: the layered model settles again under gravity anyway). Without
//    gravity the ratio often stays above 1e-3: the wall pressure relaxes (from ~3 kPa to
//    ~20 Pa in 20,000 steps, 500 discs), the contact forces that the ratio divides by
//    vanish, and rattlers fly free (local damping acts only on a force). The ratio
//    reached is reported (ErdfResult::unbalanced_ratio, summary.json).
// If the friction has fallen below mu_min and the packing still cannot grow, the target
// is too dense for the size distribution: ErdfError says so, with the porosity reached.
// Absolute sizes follow from the box, the count and the porosity: D is an output.
// The timestep is timestep_safety (0.2) of Simulation::estimate_timestep's sqrt(m/k).
// Deterministic for a given seed (and any thread count).
#pragma once
#include <cstdint>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "claydem/contact/laws.h"
#include "claydem/core/clusters.h"
#include "claydem/core/material.h"

namespace claydem::generate {

struct ErdfSpec {
  core::Vec2 lo, hi;            // box corners, m
  int64_t count = 0;            // discs, or clusters when `clusters`
  double diameter_ratio = 3.0;  // D_max / D_min of the uniform diameter distribution
  bool clusters = false;
  double cluster_ratio = 0.9;       // second disc diameter / first (the paper: 0.9)
  double cluster_size_ratio = 2.0;  // big clusters / small clusters (the paper: 2, 50% each)
  double porosity = 0.2;            // target, in (0, 1)
  double porosity_tolerance = 0.0;  // reached at porosity <= target + this (see erdf.cpp)
  double timestep_safety = 0.2;     // of the sqrt(m/k) estimate, as simulation.timestep_safety
  double stress_Pa = 5e3;           // small isotropic stress of the growth phase
  double growth_per_cycle = 0.004;  // largest relative radius growth in one cycle
  int64_t steps_per_cycle = 50;
  double friction_decrease = 0.05;  // relative friction decrease per jammed cycle
  double mu_min = 1e-4;
  double stable_ratio = 1e-3;       // unbalanced-force ratio of the final stabilisation
  int64_t stabilise_steps = 20000;  // at most, for the final stabilisation
  int64_t max_steps = 2'000'000;
  uint64_t seed = 1;
  // Called about once a second of wall time: (step, porosity now, friction now).
  std::function<void(int64_t, double, double)> progress;
};

struct ErdfResult {
  std::vector<core::DiscShape> discs;                  // free discs
  std::vector<std::vector<core::DiscShape>> clusters;  // member discs of each cluster
  double porosity = 0.0;            // reached, measured away from the walls (see above)
  double porosity_whole_box = 0.0;  // solid area / box area, wall bands included
  double final_stress_Pa = 0.0;
  double lowest_mu = 0.0;           // friction reached during growth
  double d_min = 0.0, d_max = 0.0;  // actual diameters (discs) or cluster big-disc diameters
  int64_t steps = 0;
  double unbalanced_ratio = 0.0;
};

class ErdfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `mat` the particle material (density, kn, ks, mu); `law` the particle-particle contact
// law to use (stiffness, final friction); walls are frictionless with the same stiffness.
ErdfResult erdf(const ErdfSpec& spec, const core::Material& mat, const contact::PairLaw& law);

// The mean solid area of one particle (a disc, or a cluster's union) of the size
// distribution of `spec` whose mean diameter is `mean_d` (discs: uniform between D_min and
// diameter_ratio D_min; clusters: the mean of their first discs, half of them
// cluster_size_ratio times the others, each with a second disc cluster_ratio times it).
inline double mean_particle_area(const ErdfSpec& sp, double mean_d) {
  const double q = std::numbers::pi / 4.0;
  if (!sp.clusters) {  // D uniform in [a, r a]: E[D^2] = a^2 (1 + r + r^2) / 3
    const double r = sp.diameter_ratio, a = 2.0 * mean_d / (1.0 + r);
    return q * a * a * (1.0 + r + r * r) / 3.0;
  }
  const double s = sp.cluster_size_ratio, c = sp.cluster_ratio, d = 2.0 * mean_d / (1.0 + s);
  return q * (1.0 + c * c) * d * d * (1.0 + s * s) / 2.0;  // touching discs: no overlap
}

// Porosity of a set of discs and clusters in a box (clusters by union area).
double porosity_in_box(const ErdfResult& r, core::Vec2 lo, core::Vec2 hi);

}  // namespace claydem::generate
