// Water in a barrier's cracks (field/water_load.h) against hydrostatics: the faces of a
// straight vertical crack cut down from the top of a hexagonal block of discs are all in
// water, their pressure is rho_w g (surface + head - y), the forces pushing the two sides
// apart sum to the closed form of the water's thrust on a crack of depth D,
// rho_w g (h D + D^2 / 2) (in a hexagonal packing the faces across a vertical line project
// onto it without gap or overlap: the thrust over the faces' extent from y_low to y_high is
// rho_w g [(s + h - y_low)^2 - (s + h - y_high)^2] / 2), and the forces on all discs sum to
// zero; a crack that
// does not reach the top surface carries nothing, and a broken bond whose discs still touch
// takes water only when the water pushes on it harder than they press on each other.
#include <gtest/gtest.h>

#include <cmath>

#include "claydem/field/water_load.h"
#include "claydem/generate/lattice.h"
#include "test_util.h"

namespace claydem {
namespace {

constexpr double kR = 0.01;
constexpr int kNx = 20, kNy = 12;

// The block, its discs right of x_cut moved apart by a small gap, and the bonds across the
// cut in rows [row_lo, row_hi) recorded as broken (the crack).
step::Simulation cracked_block(double x_cut, int row_lo, int row_hi, double gap = 1e-4) {
  auto s = test::make_sim(1e8, 1e8, 0.5, 2000.0);
  s.settings.gravity = {0.0, -9.81};
  const auto discs = generate::hex_block({0.0, 0.0}, kNx, kNy, kR, 0.0, 1);
  const double dy = std::sqrt(3.0) * kR;
  for (const auto& d : discs)
    s.particles.add_disc(d.centre.x + (d.centre.x > x_cut ? gap : 0.0), d.centre.y, d.r, 2000.0, 0);
  s.rebuild();
  const auto& p = s.particles;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = 0; j < p.size(); ++j) {
      if (!(p.x[i] < x_cut && p.x[j] > x_cut)) continue;
      if (std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]) > 2.0 * kR + 2.0 * gap) continue;
      const int row = static_cast<int>(std::lround((std::min(p.y[i], p.y[j]) - kR) / dy));
      if (row < row_lo || row >= row_hi || std::max(p.y[i], p.y[j]) > (row_hi - 1) * dy + kR + 1e-9)
        continue;
      step::BondEvent e{};
      e.id_i = p.id[i];
      e.id_j = p.id[j];
      e.material_i = e.material_j = 0;
      s.events.push_back(e);
    }
  return s;
}

TEST(WaterLoad, ACrackFromTheTopCarriesTheHydrostaticThrust) {
  const double x_cut = 10.25 * 2.0 * kR;  // between two columns of the block
  const int rows = 6;                     // the top six rows (five row spacings and more)
  auto s = cracked_block(x_cut, kNy - rows, kNy);
  ASSERT_GT(s.events.size(), 10u);
  const double head = 0.4, rho = 1000.0, g = 9.81;
  const field::WaterLoading w = field::water_loading(s, 0, head, rho, 0.35);
  ASSERT_EQ(w.faces.size(), s.events.size()) << "every broken bond is open";
  EXPECT_EQ(w.wet_faces, static_cast<int>(w.faces.size())) << "the crack reaches the top";
  const auto& p = s.particles;
  double top = 0.0;
  for (size_t i = 0; i < p.size(); ++i) top = std::max(top, p.y[i] + p.r[i]);
  for (const auto& f : w.faces) EXPECT_NEAR(f.pressure, rho * g * (top + head - f.cy), 1e-9);
  // the thrust on the left side, against the closed form over the faces' extent
  double fx_left = 0.0, fx_all = 0.0, fy_all = 0.0, low = top, high = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    const auto id = static_cast<size_t>(p.id[i]);
    if (p.x[i] < x_cut) fx_left += w.fx[id];
    fx_all += w.fx[id];
    fy_all += w.fy[id];
  }
  for (const auto& f : w.faces) {
    low = std::min(low, f.cy - 0.5 * f.length * std::abs(f.nx));
    high = std::max(high, f.cy + 0.5 * f.length * std::abs(f.nx));
  }
  const double a = top + head - low, b = top + head - high;
  const double thrust = 0.5 * rho * g * (a * a - b * b);
  EXPECT_NEAR(-fx_left, thrust, 0.01 * thrust) << "faces from " << low << " to " << high << " m";
  EXPECT_GT(high - low, 5 * std::sqrt(3.0) * kR) << "six rows of the block";
  EXPECT_NEAR(fx_all, 0.0, 1e-9 * thrust);
  EXPECT_NEAR(fy_all, 0.0, 1e-9 * thrust);
  EXPECT_NEAR(
      w.force,
      [&] {
        double f = 0.0;
        for (const auto& x : w.faces) f += x.pressure * x.length;
        return f;
      }(),
      1e-9 * w.force);
}

// A crack opened wider than its faces are long: its discs no longer bound one crack, the
// water (which still fills it) pushes none of them.
TEST(WaterLoad, ACrackOpenWiderThanItsFacesCarriesNothing) {
  const double length = 2.0 * kR / std::sqrt(3.0);
  for (const double gap :
       {0.5 * length, 3.0 * length}) {  // (the row pairs' gap: the diagonal ones' is less)
    auto s = cracked_block(10.25 * 2.0 * kR, kNy - 6, kNy, gap);
    ASSERT_GT(s.events.size(), 5u);
    const field::WaterLoading w = field::water_loading(s, 0, 0.4, 1000.0, 0.35);
    bool all_wet = true;
    for (const auto& f : w.faces) all_wet = all_wet && f.wet;
    EXPECT_TRUE(all_wet) << "the water fills the crack";
    if (gap < length) {
      EXPECT_EQ(w.wet_faces, static_cast<int>(w.faces.size()));
      EXPECT_GT(w.force, 0.0);
    } else {
      EXPECT_EQ(w.wet_faces, 0);
      EXPECT_EQ(w.force, 0.0);
      for (double f : w.fx) EXPECT_EQ(f, 0.0);
    }
  }
}

TEST(WaterLoad, ABuriedCrackCarriesNothing) {
  auto s = cracked_block(10.25 * 2.0 * kR, 2, 6);  // rows 2-5 of 12: far below the top
  ASSERT_GT(s.events.size(), 5u);
  const field::WaterLoading w = field::water_loading(s, 0, 0.4, 1000.0, 0.35);
  EXPECT_EQ(w.faces.size(), s.events.size());
  EXPECT_EQ(w.wet_faces, 0);
  for (double f : w.fx) EXPECT_EQ(f, 0.0);
  for (double f : w.fy) EXPECT_EQ(f, 0.0);
}

TEST(WaterLoad, WaterPartsAClosedFaceOnlyWhenItPushesHarderThanTheContact) {
  auto s = cracked_block(1e9, 0, 0);  // no cut: every disc touches its neighbours
  const auto& p = s.particles;
  // a broken bond in the top row, its discs still touching
  size_t a = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.y[i] > p.y[a] || (p.y[i] == p.y[a] && p.x[i] < p.x[a])) a = i;
  size_t b = a;
  for (size_t i = 0; i < p.size(); ++i)
    if (i != a && std::abs(p.y[i] - p.y[a]) < 1e-9 && std::abs(p.x[i] - p.x[a] - 2 * kR) < 1e-9)
      b = i;
  ASSERT_NE(a, b);
  step::BondEvent e{};
  e.id_i = p.id[a];
  e.id_j = p.id[b];
  s.events.push_back(e);
  size_t k = 0;
  for (; k < s.contacts.i.size(); ++k)
    if ((s.contacts.i[k] == static_cast<int32_t>(a) &&
         s.contacts.j[k] == static_cast<int32_t>(b)) ||
        (s.contacts.i[k] == static_cast<int32_t>(b) && s.contacts.j[k] == static_cast<int32_t>(a)))
      break;
  ASSERT_LT(k, s.contacts.i.size()) << "the two discs are in contact";
  const double head = 1.0, length = 2 * kR / std::sqrt(3.0);
  // pressed together by more than the water's push on the face: dry
  s.contacts.fn[k] = 1e6;
  field::WaterLoading w = field::water_loading(s, 0, head, 1000.0, 0.35);
  ASSERT_EQ(w.faces.size(), 1u);
  EXPECT_FALSE(w.faces[0].open);
  EXPECT_EQ(w.wet_faces, 0);
  // by less: the water parts them, with its pressure times the face's length
  s.contacts.fn[k] = 10.0;
  w = field::water_loading(s, 0, head, 1000.0, 0.35);
  ASSERT_EQ(w.wet_faces, 1);
  EXPECT_GT(w.faces[0].pressure * length, 10.0);
  EXPECT_NEAR(w.force, w.faces[0].pressure * length, 1e-9);
}

}  // namespace
}  // namespace claydem
