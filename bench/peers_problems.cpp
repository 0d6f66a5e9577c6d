#include "peers_problems.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace claydem::bench {

namespace {

using core::line_wall;

// Sets every pair law of the model to the peers' linear law (kn, ks given as CONTACT
// stiffnesses) and the damping choice.
void peers_laws(step::Simulation& s, Damping damping) {
  s.default_laws();
  for (auto& L : s.laws) {
    L.kn = kKn;
    L.ks = kKs;
    L.mu = kMu;
    L.beta = damping == Damping::kViscous ? kViscousBeta : 0.0;
  }
  s.settings.local_damping = damping == Damping::kLocal ? kLocalDamping : 0.0;
}

void common_settings(step::Simulation& s) {
  s.settings.gravity = {0.0, -9.81};
  s.settings.dt = kDt;
  s.settings.skin = kSkin;
}

void add_discs(step::Simulation& s, const XyrFile& f) {
  s.particles.reserve(static_cast<size_t>(f.n));
  for (int64_t k = 0; k < f.n; ++k) s.particles.add_disc(f.x[k], f.y[k], f.r[k], kRho, 0);
}

// The file's disc columns, once the discs are in the model: the engine's memory per particle
// is measured without a second copy of the input.
void release_discs(XyrFile& f) {
  f.x = {};
  f.y = {};
  f.r = {};
}

}  // namespace

XyrFile read_xyr(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  XyrFile f;
  std::string line;
  std::getline(in, line);
  {
    std::istringstream h(line);
    std::string hash, key;
    h >> hash >> f.kind;
    if (hash != "#") throw std::runtime_error(path + ": header must start with '#'");
    double v;
    while (h >> key >> v) {
      if (key == "N")
        f.n = static_cast<int64_t>(v);
      else if (key == "W")
        f.W = v;
      else if (key == "H")
        f.H = v;
      else if (key == "rho")
        f.rho = v;
    }
  }
  if (f.n <= 0 || !(f.W > 0.0)) throw std::runtime_error(path + ": bad header: " + line);
  if (f.rho != kRho) throw std::runtime_error(path + ": expected rho 2000");
  f.x.reserve(f.n);
  f.y.reserve(f.n);
  f.r.reserve(f.n);
  double x, y, r;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream l(line);
    if (!(l >> x >> y >> r)) throw std::runtime_error(path + ": bad line: " + line);
    f.x.push_back(x);
    f.y.push_back(y);
    f.r.push_back(r);
  }
  if (static_cast<int64_t>(f.x.size()) != f.n)
    throw std::runtime_error(path + ": " + std::to_string(f.x.size()) + " particles, header N " +
                             std::to_string(f.n));
  return f;
}

Problem make_box_problem(const std::string& xyr_path, Damping damping) {
  Problem pb;
  pb.file = read_xyr(xyr_path);
  auto& s = pb.sim;
  s.materials.push_back({"grain", kRho, 2 * kKn, 2 * kKs, kMu});  // laws overridden below
  peers_laws(s, damping);
  common_settings(s);
  add_discs(s, pb.file);
  s.walls.push_back(line_wall("left", {0.0, 0.0}, {1.0, 0.0}, 0));
  s.walls.push_back(line_wall("right", {pb.file.W, 0.0}, {-1.0, 0.0}, 0));
  s.walls.push_back(line_wall("floor", {0.0, 0.0}, {0.0, 1.0}, 0));
  release_discs(pb.file);
  return pb;
}

Problem make_p2_problem(const std::string& xyr_path, Damping damping) {
  Problem pb;
  pb.file = read_xyr(xyr_path);
  auto& s = pb.sim;
  s.materials.push_back({"grain", kRho, 2 * kKn, 2 * kKs, kMu});
  s.materials.push_back({"platen", kRho, 2 * kKn, 2 * kKs, kMu});
  peers_laws(s, damping);
  // grain-grain: PFC contact bond, strengths 1e8 Pa x pi r^2 (claydem: C = a * Dmin/2).
  double rmin = pb.file.r[0];
  for (double r : pb.file.r) rmin = std::min(rmin, r);
  auto& L = s.law(0, 0);
  L.rule = contact::BondRule::kPfc;
  L.an = kBondStrengthPa * std::numbers::pi * rmin * rmin / rmin;
  L.as = L.an;
  common_settings(s);
  add_discs(s, pb.file);
  s.walls.push_back(line_wall("floor", {0.0, 0.0}, {0.0, 1.0}, 1));
  auto top = line_wall("top", {0.0, pb.file.H}, {0.0, -1.0}, 1);
  top.velocity = {0.0, -kPlatenSpeed};
  s.walls.push_back(top);
  pb.bonds_installed = s.install_bonds(0, 0, 1e-4 * 2.0 * rmin);
  release_discs(pb.file);
  return pb;
}

int64_t touching_pairs(const step::Simulation& s) {
  const auto& p = s.particles;
  const auto& c = s.contacts;
  int64_t n = 0;
  for (size_t k = 0; k < c.size(); ++k) {
    const int32_t i = c.i[k], j = c.j[k];
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], rs = p.r[i] + p.r[j];
    n += (dx * dx + dy * dy < rs * rs) ? 1 : 0;
  }
  return n;
}

double kinetic_energy(const step::Simulation& s) {
  const auto& p = s.particles;
  double ke = 0.0;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.body[i] < 0)
      ke += 0.5 / p.inv_mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) +
            0.5 / p.inv_inertia[i] * p.omega[i] * p.omega[i];
  return ke;
}

namespace {
template <class T>
size_t cap(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

size_t public_state_bytes(const step::Simulation& s) {
  const auto& p = s.particles;
  size_t b = 0;
  for (const auto* v : {&p.x, &p.y, &p.vx, &p.vy, &p.theta, &p.omega, &p.fx, &p.fy, &p.tq, &p.r,
                        &p.inv_mass, &p.inv_inertia, &p.mass_eff})
    b += cap(*v);
  b += cap(p.material) + cap(p.body) + cap(p.fixity) + cap(p.id);
  const auto& c = s.contacts;
  b += cap(c.i) + cap(c.j) + cap(c.fs) + cap(c.fn) + cap(c.flags) + cap(c.force) + cap(c.start) +
       cap(c.jstart) + cap(c.jlist) + cap(c.jlow);
  const auto& w = s.wall_contacts;
  b += cap(w.p) + cap(w.w) + cap(w.fs) + cap(w.fn) + cap(w.flags) + cap(w.fx) + cap(w.fy) +
       cap(w.tq) + cap(w.start);
  return b;
}

}  // namespace claydem::bench
