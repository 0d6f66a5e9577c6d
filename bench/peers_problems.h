// claydem bench: the peers' benchmark problems P1, P2, P3 (../shared/peers/README.md beside the
// checkout).
//
// Loads a peers' .xyr state file (line 1 '# <kind> N <N> W <W> H <H> rho 2000', then one
// 'x y r' line per particle, particle id = line number) into a Simulation set up with the
// peers' common model (README section 2):
//   rho 2000 kg/m^3, gravity 9.81 m/s^2 along -y, linear contact kn = ks = 1e7 N/m set
//   directly on the pair laws (not through claydem's series combination of particle
//   stiffnesses), mu 0.5, dt = 0.2 sqrt(m_min/kn) = 2.506628e-5 s, Verlet skin 0.005 m,
//   line walls with the same pair law as particle pairs.
// Damping: claydem has no way to reproduce both peers' choices exactly, see Damping.
// Units: SI, unit thickness.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "claydem/step/simulation.h"

namespace claydem::bench {

struct XyrFile {
  std::string kind;  // p1 | p2 | p3
  int64_t n = 0;
  double W = 0.0, H = 0.0, rho = 0.0;
  std::vector<double> x, y, r;
};

// Throws std::runtime_error on a malformed file or a particle count that differs from
// the header's N.
XyrFile read_xyr(const std::string& path);

enum class Damping {
  kLocal,    // claydem local damping 0.2 (like YADE's 0.2, but claydem also damps gravity)
  kViscous,  // normal dashpot beta = 0.18 of critical (LAMMPS gamman = 2000 1/s for a
             // mean pair of D = 0.02 m discs), no local damping
};

constexpr double kRho = 2000.0;
constexpr double kKn = 1e7, kKs = 1e7, kMu = 0.5;
constexpr double kDt = 2.506628e-5;  // 0.2 sqrt(2000 pi 0.005^2 / 1e7)
constexpr double kSkin = 0.005;
constexpr double kLocalDamping = 0.2;
constexpr double kViscousBeta = 0.18;
// P2
constexpr double kPlatenSpeed = 0.05;    // m/s, top platen moving down
constexpr double kBondStrengthPa = 1e8;  // strength x pi r^2 = 31.4 kN per bond

struct Problem {
  step::Simulation sim;
  XyrFile file;
  int64_t bonds_installed = 0;  // P2 only
};

// P1 / P3: discs from the file, walls x = 0 (+x), x = W (-x), y = 0 (+y).
Problem make_box_problem(const std::string& xyr_path, Damping damping);
// P2: hex block from the file, every pair closer than D (1e-4 D tolerance) bonded with a
// PFC contact bond of strength 1e8 Pa x pi r^2 in normal and shear; floor y = 0 fixed,
// top platen at y = H moving down at 0.05 m/s; no lateral walls; wall contacts
// non-cohesive (separate wall material, same linear law).
Problem make_p2_problem(const std::string& xyr_path, Damping damping);

// Particle-particle contacts with overlap > 0 at the current positions (bonded or not).
int64_t touching_pairs(const step::Simulation& s);
// Kinetic energy from the stored (half-step) velocities, J/m.
double kinetic_energy(const step::Simulation& s);
// Bytes held by the Simulation's public containers (capacity, not size): particles,
// contact and wall-contact lists. Private scratch (neighbour grid, merge scratch,
// build positions) is not reachable from outside and not counted.
size_t public_state_bytes(const step::Simulation& s);

}  // namespace claydem::bench
