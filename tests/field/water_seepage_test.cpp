// Water in a barrier's cracks at the steady seepage's pressure ([water] pressure = "seepage",
// field/crack_seepage.h) against closed forms, on a hexagonal block of clay discs drained at
// its bottom face with water ponded h over its top:
// * an intact layer: the pores' pressure is the closed form of one-dimensional steady seepage
//   (Darcy's law, continuity: a linear head), rho_w g h D / H at a height D over the drained
//   base of a layer H thick; without water ponded it is 0 everywhere;
// * a buried horizontal crack, open: it carries the seepage's pressure at its height, that
//   closed form, to half a flow cell's head difference (the flow model's crack takes the
//   head of the cells it lies in) and to 2 % with cells of half a diameter (the hydrostatic
//   filling gives it none: it is not joined to the top);
// * a crack from the top face down: joined to the pond, the head losses along it negligible
//   beside the clay's: every face at its hydrostatic pressure to 1 %;
// * a crack from the bottom face up: it drains into the base, no water pushes it;
// and the forces on the discs sum to zero, the forces' magnitudes to pressure times length.
#include <gtest/gtest.h>

#include <cmath>

#include "claydem/field/barrier_tightness.h"
#include "claydem/field/crack_seepage.h"
#include "claydem/field/water_load.h"
#include "claydem/generate/lattice.h"
#include "test_util.h"

namespace claydem {
namespace {

constexpr double kR = 0.01, kRho = 1000.0, kG = 9.81;
constexpr int kNx = 30, kNy = 12;

struct Block {
  step::Simulation sim;
  scenario::CapCoverSpec spec;
  double y0 = 0.0, y1 = 0.0;  // the clay's bottom and top faces
};

// The block with the discs on the far side of a cut moved apart by `gap` (across x = x_cut
// when vertical, else above y = y_cut) and the bonds across the cut that `broken` selects
// recorded as broken.
template <class Broken>
Block cracked(bool vertical, double cut, Broken broken, double gap = 1e-4) {
  Block b{test::make_sim(1e8, 1e8, 0.5, 2000.0), {}, 0.0, 0.0};
  auto& s = b.sim;
  s.settings.gravity = {0.0, -kG};
  for (const auto& d : generate::hex_block({0.0, 0.0}, kNx, kNy, kR, 0.0, 1)) {
    const bool far = vertical ? d.centre.x > cut : d.centre.y > cut;
    s.particles.add_disc(d.centre.x + (vertical && far ? gap : 0.0),
                         d.centre.y + (!vertical && far ? gap : 0.0), d.r, 2000.0, 0);
  }
  s.walls.push_back(test::line_wall({0.0, -1.0}, {0.0, 1.0}));
  s.rebuild();
  const auto& p = s.particles;
  b.y0 = 1e300;
  b.y1 = -1e300;
  for (size_t i = 0; i < p.size(); ++i) {
    b.y0 = std::min(b.y0, p.y[i] - p.r[i]);
    b.y1 = std::max(b.y1, p.y[i] + p.r[i]);
  }
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = 0; j < p.size(); ++j) {
      const bool across = vertical ? p.x[i] < cut && p.x[j] > cut : p.y[i] < cut && p.y[j] > cut;
      if (!across || std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]) > 2.0 * kR + 2.0 * gap) continue;
      if (!broken(0.5 * (p.x[i] + p.x[j]), 0.5 * (p.y[i] + p.y[j]))) continue;
      step::BondEvent e{};
      e.id_i = p.id[i];
      e.id_j = p.id[j];
      e.material_i = e.material_j = 0;
      s.events.push_back(e);
    }
  b.spec.enabled = true;
  b.spec.clay = 0;
  b.spec.sand = -1;  // the clay's bottom face drained
  b.spec.plate_wall = 0;
  return b;
}

// The water's loading at the seepage's pressure, with the reference at the current state.
field::WaterLoading seep(const Block& b, double head,
                         std::vector<field::FaceSeepage>* out = nullptr) {
  const auto& p = b.sim.particles;
  std::vector<double> rx(p.size()), ry(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    rx[p.id[i]] = p.x[i];
    ry[p.id[i]] = p.y[i];
  }
  field::BarrierTightness t(b.spec);
  t.set_reference(b.sim, rx, ry);
  EXPECT_NEAR(t.drained_base_y(), b.y0, 1e-12);
  const std::vector<field::FaceSeepage> faces = field::face_seepage(t, t.read_flow(b.sim));
  if (out != nullptr) *out = faces;
  return field::water_loading(b.sim, 0, head, kRho, 0.35, &faces);
}

void expect_balanced(const field::WaterLoading& w) {
  double fx = 0.0, fy = 0.0, mag = 0.0, pl = 0.0;
  for (size_t k = 0; k < w.fx.size(); ++k) {
    fx += w.fx[k];
    fy += w.fy[k];
  }
  for (const auto& f : w.faces) pl += f.pressure * f.length;
  for (size_t k = 0; k < w.fx.size(); ++k) mag += std::hypot(w.fx[k], w.fy[k]);
  EXPECT_NEAR(fx, 0.0, 1e-9 * (1.0 + w.force));
  EXPECT_NEAR(fy, 0.0, 1e-9 * (1.0 + w.force));
  EXPECT_NEAR(w.force, pl, 1e-9 * (1.0 + pl));
  // each face pushes its two discs apart with p L: the discs' forces add up to 2 p L at most
  EXPECT_LE(mag, 2.0 * pl * (1.0 + 1e-9));
}

TEST(WaterSeepage, TheIntactLayersPoresFollowTheClosedFormOfSteadySeepage) {
  auto b = cracked(false, -1.0, [](double, double) { return false; });
  field::BarrierTightness t(b.spec);
  const auto& p = b.sim.particles;
  std::vector<double> rx(p.size()), ry(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    rx[p.id[i]] = p.x[i];
    ry[p.id[i]] = p.y[i];
  }
  t.set_reference(b.sim, rx, ry);
  const auto reading = t.read_flow(b.sim);
  const double H = b.y1 - b.y0;
  EXPECT_NEAR(reading.flow.k_eq, b.spec.clay_conductivity, 1e-6 * b.spec.clay_conductivity);
  // the head is linear: phi = D / H, at every depth and across the block
  for (double f : {0.0, 0.1, 0.27, 0.5, 0.73, 0.9, 1.0})
    for (double x : {0.05, 0.3, 0.55})
      EXPECT_NEAR(field::pore_head_at(reading.flow, x, b.y0 + f * H), f, 1e-9) << f << " " << x;
}

TEST(WaterSeepage, ABuriedOpenCrackCarriesTheSeepagesPressure) {
  // the bonds between rows 3 and 4 of 12, over the middle third of the block, broken and open
  const double dy = std::sqrt(3.0) * kR, y_cut = kR + 3.5 * dy;
  auto b = cracked(false, y_cut, [](double x, double) { return x > 0.2 && x < 0.4; });
  ASSERT_GT(b.sim.events.size(), 10u);
  const double head = 1.0, H = b.y1 - b.y0;
  std::vector<field::FaceSeepage> fs;
  const field::WaterLoading w = seep(b, head, &fs);
  ASSERT_EQ(w.faces.size(), b.sim.events.size());
  EXPECT_EQ(w.wet_faces, static_cast<int>(w.faces.size()));
  // the crack's pressure: the closed form at its height (its faces' mean), the faces about it
  // by the water's own weight over their height differences
  double pl = 0.0, l = 0.0, dl = 0.0;
  for (const auto& f : w.faces) {
    pl += f.pressure * f.length;
    l += f.length;
    dl += (f.cy - b.y0) * f.length;
  }
  const double D = dl / l, closed = kRho * kG * head * D / H;
  // the flow model's crack takes the head of the cells it lies in (their centres'): within
  // half a cell's head difference of the closed form
  const double cell = b.spec.flow_cell_diameters * 2.0 * kR;
  EXPECT_NEAR(pl / l, closed, kRho * kG * head * 0.5 * cell / H) << "D = " << D;
  EXPECT_GT(std::abs(pl / l - closed), 0.01 * closed) << "a cell 2 diameters tall";
  expect_balanced(w);
  // the water's depths: the faces' below the block's top over its thickness
  double lo = 1.0, hi = 0.0;
  for (const auto& f : w.faces) {
    lo = std::min(lo, (b.y1 - f.cy) / H);
    hi = std::max(hi, (b.y1 - f.cy) / H);
  }
  EXPECT_NEAR(w.wet_depth_min, lo, 1e-12);
  EXPECT_NEAR(w.wet_depth_max, hi, 1e-12);
  EXPECT_GT(lo, 0.6);
  EXPECT_LT(hi, 0.75);
  // and converges to it with the cells (13 % off with cells of 2 diameters, 0.7 % with
  // cells of half a diameter)
  b.spec.flow_cell_diameters = 0.5;
  const field::WaterLoading fine = seep(b, head);
  double pl_fine = 0.0;
  for (const auto& f : fine.faces) pl_fine += f.pressure * f.length;
  EXPECT_NEAR(pl_fine / l, closed, 0.02 * closed) << "cells of half a diameter";
  for (const auto& f : fine.faces)
    EXPECT_NEAR(f.pressure, pl_fine / l + kRho * kG * (D - (f.cy - b.y0)), 0.01 * closed);
  // hydrostatic filling from the top: the crack is not joined to it, it carries nothing
  const field::WaterLoading dry = field::water_loading(b.sim, 0, head, kRho, 0.35);
  EXPECT_EQ(dry.wet_faces, 0);
  // no water ponded: the steady seepage's pressure is 0 everywhere (phi P = (1 - phi) D)
  const field::WaterLoading none = seep(b, 0.0);
  for (const auto& f : none.faces) EXPECT_LT(f.pressure, 1e-6 * closed);
}

TEST(WaterSeepage, ACrackFromTheTopStandsHydrostaticAndOneFromTheBottomDrains) {
  const double x_cut = 15.25 * 2.0 * kR, y_mid = kR + 5.5 * std::sqrt(3.0) * kR;
  const double head = 0.4;
  {  // the top six rows of twelve
    auto b = cracked(true, x_cut, [&](double, double y) { return y > y_mid; });
    ASSERT_GT(b.sim.events.size(), 8u);
    const field::WaterLoading w = seep(b, head);
    ASSERT_EQ(w.wet_faces, static_cast<int>(w.faces.size()));
    for (const auto& f : w.faces) {
      const double hydro = kRho * kG * (b.y1 + head - f.cy);
      EXPECT_NEAR(f.pressure, hydro, 0.01 * hydro) << "face at y = " << f.cy;
    }
    expect_balanced(w);
  }
  {  // the bottom six rows: joined to the drained face
    auto b = cracked(true, x_cut, [&](double, double y) { return y < y_mid; });
    ASSERT_GT(b.sim.events.size(), 8u);
    const field::WaterLoading w = seep(b, head);
    EXPECT_EQ(w.wet_faces, 0);
    for (double f : w.fx) EXPECT_EQ(f, 0.0);
  }
}

}  // namespace
}  // namespace claydem
