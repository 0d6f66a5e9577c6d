// A water-filled edge crack in an elastic bonded block (field/water_load.h driving the
// engine) against the elasticity solution: an edge crack of depth a in a half-plane with a
// uniform pressure p on its faces opens at its mouth by CMOD = 4 x 1.4543 p a / E' (Tada,
// Paris & Irwin, The Stress Analysis of Cracks Handbook, the edge crack of a semi-infinite
// plate), E' = E for the hexagonal lattice with ks = kn (nu = 0: plane stress and plane
// strain alike), E = sqrt(3) Kn (tests/step/lattice_modulus_test.cpp). The hydrostatic
// pressure varies by a/h over the crack; the mean one is used. The block is 14 crack depths
// wide and 8.4 deep, resting on a floor: it opens 1.02 times the half-plane's CMOD (half as
// wide and deep, 1.15 times: the finite block bends), the same after 24000 and 32000 steps.
#include <gtest/gtest.h>

#include <cmath>

#include "claydem/field/water_load.h"
#include "claydem/generate/lattice.h"
#include "test_util.h"

namespace claydem {
namespace {

TEST(WaterCrack, AFilledEdgeCrackOpensAsTheElasticSolution) {
  constexpr double r = 0.01, kn = 1e8;  // particle stiffness: contact Kn = kn / 2
  constexpr int nx = 100, ny = 68, rows = 8;
  auto s = test::make_sim(kn, kn, 0.5, 2000.0);
  s.materials.push_back({"floor", 1.0, 1e11, 1e11, 0.5});
  s.default_laws();
  s.laws[0].rule = contact::BondRule::kPfc;  // unbreakable bonds: an elastic block
  s.laws[0].an = s.laws[0].as = 1e15;
  s.settings.gravity = {0.0, -9.81};
  s.settings.local_damping = 0.7;
  const double x_cut = (nx / 2 + 0.25) * 2.0 * r, dy = std::sqrt(3.0) * r, opening = 1e-7;
  // the right half a hair apart (the crack's faces open; the bonds below it bond across)
  for (const auto& d : generate::hex_block({0.0, 0.0}, nx, ny, r))
    s.particles.add_disc(d.centre.x + (d.centre.x > x_cut ? opening : 0.0), d.centre.y, d.r, 2000.0,
                         0);
  s.walls.push_back(test::line_wall({0.0, 0.0}, {0.0, 1.0}, 1));
  s.rebuild();
  s.settings.dt = s.estimate_timestep(0.2);
  ASSERT_GT(s.install_bonds(0, 0, 2.0 * opening), 0);
  // the crack: the bonds across the cut in the top `rows` rows, broken
  const auto& p = s.particles;
  const double y_top_row = (ny - 1) * dy + r;
  auto& c = s.contacts;
  int cut = 0;
  for (size_t k = 0; k < c.i.size(); ++k) {
    const int32_t i = c.i[k], j = c.j[k];
    if ((p.x[i] < x_cut) == (p.x[j] < x_cut)) continue;
    if (std::min(p.y[i], p.y[j]) < y_top_row - (rows - 1) * dy - 1e-9) continue;
    c.flags[k] &= static_cast<uint8_t>(~contact::kBonded);
    step::BondEvent e{};
    e.id_i = p.id[i];
    e.id_j = p.id[j];
    s.events.push_back(e);
    ++cut;
  }
  ASSERT_GT(cut, 2 * rows - 2);
  // the mouth: the top row's pair across the cut
  int32_t left = -1, right = -1;
  for (size_t i = 0; i < p.size(); ++i) {
    if (std::abs(p.y[i] - y_top_row) > 1e-9) continue;
    if (p.x[i] < x_cut && (left < 0 || p.x[i] > p.x[left])) left = static_cast<int32_t>(i);
    if (p.x[i] > x_cut && (right < 0 || p.x[i] < p.x[right])) right = static_cast<int32_t>(i);
  }
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  const int32_t id_l = p.id[left], id_r = p.id[right];
  const double head = 10.0, rho = 1000.0, g = 9.81;
  // settle under gravity and the water, the pressures updated as the crack opens
  for (int k = 0; k < 24000; ++k) {
    if (k % 100 == 0) {
      field::WaterLoading w = field::water_loading(s, 0, head, rho, 0.35);
      ASSERT_EQ(w.wet_faces, cut) << "the whole crack is in water";
      s.set_applied_forces(std::move(w.fx), std::move(w.fy));
    }
    s.step();
  }
  size_t il = 0, ir = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.id[i] == id_l) il = i;
    if (p.id[i] == id_r) ir = i;
  }
  const double cmod = std::hypot(p.x[ir] - p.x[il], p.y[ir] - p.y[il]) - 2.0 * r - opening;
  // the crack's depth: from the block's surface (the top discs' tops) to its tip (the
  // lowest face's lower end: a row spacing below the lowest cut row's centres, half of it)
  const double top = y_top_row + r, tip = y_top_row - (rows - 1) * dy - 0.5 * dy;
  const double a = top - tip, E = std::sqrt(3.0) * 0.5 * kn;
  const double pm = rho * g * (head + 0.5 * a);
  const double expected = 4.0 * 1.4543 * pm * a / E;
  EXPECT_NEAR(cmod, expected, 0.05 * expected)
      << "crack depth " << a << " m, CMOD " << cmod << " m against " << expected << " m";
}

}  // namespace
}  // namespace claydem
