// The paper's bond failure rules: single bond pulled and sheared, at the law level
// (exact) and through the engine.
#include <gtest/gtest.h>

#include <cmath>

#include "claydem/contact/laws.h"
#include "test_util.h"

namespace claydem {
namespace {

using contact::BondRule;

struct ShearRun {
  double peak = 0.0, residual = 0.0;
  bool bonded = true;
  bool yielded = false;
  int shear_events = 0;
};

// Drives one bonded contact at constant normal force N, shear displacement rate v.
ShearRun shear(BondRule rule, double N, double cs, double mu) {
  contact::PairLaw L;
  L.kn = 1e7;
  L.ks = 1e7;
  L.mu = mu;
  L.rule = rule;
  const double rmin = 0.01;
  L.an = 1e9;
  L.as = cs / rmin;
  double fs = 0.0;
  uint8_t flags = contact::kBonded | contact::kWasBonded;
  ShearRun out;
  const double dt = 1e-5, v = 1e-3;  // increment ks v dt = 0.1 N
  for (int k = 0; k < 40000; ++k) {
    contact::apply_law(L, N / L.kn, 0.0, v, dt, 1.0, rmin, fs, flags);
    if (flags & contact::kEventShear) {
      ++out.shear_events;
      flags &= ~contact::kEventShear;
    }
    out.peak = std::max(out.peak, fs);
  }
  out.residual = fs;
  out.bonded = flags & contact::kBonded;
  out.yielded = flags & contact::kYielded;
  return out;
}

constexpr double kInc = 0.1 + 1e-9;  // one shear increment, N

TEST(BondLaw, PfcPeakThenFriction) {
  const double N = 500, mu = 0.5;
  for (double cs : {1000.0, 100.0}) {
    const ShearRun r = shear(BondRule::kPfc, N, cs, mu);
    EXPECT_NEAR(r.peak, std::max(cs, mu * N), kInc) << "Cs " << cs;
    EXPECT_DOUBLE_EQ(r.residual, mu * N);
    EXPECT_FALSE(r.bonded);
    EXPECT_FALSE(r.yielded);
    EXPECT_EQ(r.shear_events, 1);
  }
}

TEST(BondLaw, Law1SumThenFriction) {
  const double N = 500, mu = 0.5, cs = 1000;
  const ShearRun r = shear(BondRule::kLaw1, N, cs, mu);
  EXPECT_NEAR(r.peak, cs + mu * N, kInc);
  EXPECT_DOUBLE_EQ(r.residual, mu * N);
  EXPECT_FALSE(r.bonded);
  EXPECT_EQ(r.shear_events, 1);
}

TEST(BondLaw, Law2PlateauBondKept) {
  const double N = 500, mu = 0.5;
  for (double cs : {1000.0, 100.0}) {
    const ShearRun r = shear(BondRule::kLaw2, N, cs, mu);
    EXPECT_DOUBLE_EQ(r.peak, std::max(cs, mu * N));
    EXPECT_DOUBLE_EQ(r.residual, std::max(cs, mu * N));
    EXPECT_TRUE(r.bonded);
    EXPECT_TRUE(r.yielded);  // kept, but marked as sheared plastically
    EXPECT_EQ(r.shear_events, 0);
  }
}

TEST(BondLaw, Law3PlateauSumBondKept) {
  const double N = 500, mu = 0.5, cs = 1000;
  const ShearRun r = shear(BondRule::kLaw3, N, cs, mu);
  EXPECT_DOUBLE_EQ(r.peak, cs + mu * N);
  EXPECT_DOUBLE_EQ(r.residual, cs + mu * N);
  EXPECT_TRUE(r.bonded);
}

TEST(BondLaw, TensileNormalForceLowersSumLimitNeverBelowZero) {
  // law3 at a tensile normal force: limit Cs + mu Fn, clipped at zero.
  contact::PairLaw L{{1e7, 1e7, 0.5, BondRule::kLaw3, 1e9, 100.0 / 0.01, 0.0}, {}};
  double fs = 0.0;
  uint8_t flags = contact::kBonded;
  contact::apply_law(L, -50.0 / 1e7, 0.0, 1.0, 1.0, 1.0, 0.01, fs, flags);  // Fn = -50
  EXPECT_DOUBLE_EQ(fs, 100.0 - 0.5 * 50.0);
  contact::apply_law(L, -400.0 / 1e7, 0.0, 1.0, 1.0, 1.0, 0.01, fs, flags);  // Fn = -400
  EXPECT_DOUBLE_EQ(fs, 0.0);
  EXPECT_TRUE(flags & contact::kBonded);
}

TEST(BondLaw, UnbondedContactHasNoTension) {
  contact::PairLaw L{{1e7, 1e7, 0.5, BondRule::kPfc, 1e5, 1e5, 0.0}, {}};
  double fs = 3.0;
  uint8_t flags = 0;
  const auto res = contact::apply_law(L, -1e-6, 0.0, 0.0, 1e-5, 1.0, 0.01, fs, flags);
  EXPECT_EQ(res.fn, 0.0);
  EXPECT_EQ(fs, 0.0);
}

// Through the engine: two bonded discs, one held, the other pulled apart at speed v.
TEST(BondEngine, PullFailsAtCnWithinOneStep) {
  const double kn = 2e7, r = 0.01, rho = 2000.0, v = 1e-3, an = 1e5;
  auto s = test::make_sim(kn, kn, 0.5, rho);
  s.laws[0].rule = BondRule::kPfc;
  s.laws[0].an = an;
  s.laws[0].as = an;
  s.particles.add_disc(0.0, 0.0, r, rho, 0);
  s.particles.add_disc(2 * r, 0.0, r, rho, 0);
  s.particles.fixity = {core::kFixVx | core::kFixVy | core::kFixSpin,
                        core::kFixVx | core::kFixVy | core::kFixSpin};
  s.particles.vx[1] = v;
  s.settings.dt = 1e-5;
  ASSERT_EQ(s.install_bonds(0, 0, 1e-9), 1);
  const double cn = an * r, Kn = 0.5 * kn;
  double max_tension = 0.0;
  while (s.events.empty() && s.step_count < 1000000) {
    s.step();
    if (!s.contacts.fn.empty()) max_tension = std::max(max_tension, -s.contacts.fn[0]);
  }
  ASSERT_EQ(s.events.size(), 1u);
  const auto& e = s.events[0];
  EXPECT_EQ(e.mode, step::FailureMode::kTensile);
  EXPECT_GT(-e.fn, cn);
  EXPECT_LE(-e.fn - cn, Kn * v * s.settings.dt * 1.0001);
  EXPECT_EQ(s.broken_tensile, 1);
  EXPECT_EQ(s.bonds_intact(), 0);
  // the pair carried tension across a gap before failing
  EXPECT_GT(max_tension, 0.99 * cn);
  // after failure: no force between the separating discs
  s.run(10);
  EXPECT_EQ(s.particles.fx[0], 0.0);
}

// Through the engine: bonded pair at normal force N sheared tangentially (law1).
TEST(BondEngine, ShearPeakLaw1) {
  const double kn = 2e7, r = 0.01, rho = 2000.0, v = 1e-3, N = 500.0, mu = 0.5;
  auto s = test::make_sim(kn, kn, mu, rho);
  s.laws[0].rule = BondRule::kLaw1;
  s.laws[0].an = 1e7;
  s.laws[0].as = 1000.0 / r;  // Cs = 1000 N
  const double Kn = 0.5 * kn;
  s.particles.add_disc(0.0, 0.0, r, rho, 0);
  s.particles.add_disc(0.0, 2 * r - N / Kn, r, rho, 0);
  const uint8_t all = core::kFixVx | core::kFixVy | core::kFixSpin;
  s.particles.fixity = {all, all};
  s.particles.vx[1] = v;
  s.settings.dt = 1e-5;
  ASSERT_EQ(s.install_bonds(0, 0, 0.0), 1);
  double peak = 0.0;
  for (int k = 0; k < 30000; ++k) {
    s.step();
    peak = std::max(peak, std::abs(s.contacts.fs[0]));
  }
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_EQ(s.events[0].mode, step::FailureMode::kShear);
  EXPECT_NEAR(peak / (1000.0 + mu * N), 1.0, 0.01);
  EXPECT_NEAR(std::abs(s.contacts.fs[0]) / (mu * std::abs(s.contacts.fn[0])), 1.0, 1e-9);
}

}  // namespace
}  // namespace claydem
