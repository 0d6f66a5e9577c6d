// analysis::solve_barrier_flow and analysis::seal_ligament against closed forms, each on two
// grids: straight cracks across the layer at any angle and offset (k + T sin(theta) / W),
// channels in series (a zig-zag), in parallel (two branches of a Y) and through a T junction,
// two cracks crossing, a crack short of the bottom face (between k and k / (1 - d / H)), no
// crack, cracks along the faces, the layer under the barrier in series, the conservation of
// water; the seal's ligament of a crack short of the bottom face and of two cracks from the
// two faces; the hydraulic aperture law.
#include <gtest/gtest.h>

#include <cmath>

#include "claydem/analysis/barrier_flow.h"
#include "claydem/analysis/seal_ligament.h"

using namespace claydem::analysis;

namespace {
// the layer of the barrier flow checks: 2.4 m wide, 0.36 m thick
constexpr double kX0 = -1.2, kX1 = 1.2, kY0 = 0.0, kY1 = 0.36, kW = 2.4, kH = 0.36;
constexpr double kClay = 1e-9;  // m/s
constexpr double kA = 1e-4;     // 0.1 mm: T / W = 3.4e-7 m/s, 340 x the clay
const FlowGrid kCoarse{kX0, kY0, kX1, kY1, 48, 8}, kFine{kX0, kY0, kX1, kY1, 96, 16};
const double kT = cubic_law_transmissivity(kA);
constexpr double kPi = 3.14159265358979323846;

// the segment from (x0, y0) to (x1, y1)
CrackSegment from_to(double x0, double y0, double x1, double y1, double a = kA) {
  const double L = std::hypot(x1 - x0, y1 - y0);
  return {0.5 * (x0 + x1), 0.5 * (y0 + y1), (x1 - x0) / L, (y1 - y0) / L, L, a};
}
// a straight crack across the layer at theta degrees from the faces, through (x, mid-depth),
// a little longer than the layer is thick (clipped at the faces)
CrackSegment across(double theta_deg, double x) {
  const double t = theta_deg * kPi / 180.0;
  return {x, 0.5 * kH, std::cos(t), std::sin(t), 1.02 * kH / std::sin(t), kA};
}
// k_eq = k + T H / (W R) for a network of hydraulic resistance R (sum of l / T in series)
double with_resistance(double R) {
  return kClay + kH / (kW * R);
}
}  // namespace

TEST(BarrierFlow, CubicLaw) {
  // rho g a^3 / (12 mu) for a = 0.1 mm: 998.2 * 9.81 * 1e-12 / 1.2024e-2
  EXPECT_NEAR(cubic_law_transmissivity(1e-4), 998.2 * 9.81 * 1e-12 / (12 * 1.002e-3), 1e-20);
}

TEST(BarrierFlow, IntactLayerIsTheClay) {
  for (const FlowGrid& g : {kCoarse, kFine}) {
    const FlowResult r = solve_barrier_flow(g, kClay, {}, -0.6, 0.6);
    EXPECT_NEAR(r.k_eq, kClay, 1e-9 * kClay);
    EXPECT_NEAR(r.q_total, kClay * kW / kH, 1e-6 * kClay * kW / kH);  // k W / H for 1 m of head
    EXPECT_NEAR(r.q_window / r.q_total, 0.5, 1e-9);
  }
}

TEST(BarrierFlow, StraightCrackAtAnyAngleAndOffsetAddsTSinThetaOverW) {
  for (double theta : {10.0, 30.0, 45.0, 60.0, 80.0, 90.0})
    for (double x : {0.0, 0.0137, 0.0251, 0.0333}) {
      const double exact = kClay + kT * std::sin(theta * kPi / 180.0) / kW;
      const double coarse = solve_barrier_flow(kCoarse, kClay, {across(theta, x)}, 0, 0).k_eq;
      const double fine = solve_barrier_flow(kFine, kClay, {across(theta, x)}, 0, 0).k_eq;
      EXPECT_NEAR(coarse, exact, 0.05 * exact) << theta << " deg at x = " << x;
      EXPECT_NEAR(fine, exact, 0.05 * exact) << theta << " deg at x = " << x;
      EXPECT_NEAR(fine, coarse, 0.05 * coarse) << theta << " deg at x = " << x;
    }
}

TEST(BarrierFlow, ChannelsInSeriesInParallelAndThroughJunctions) {
  const double ym = 0.5 * kH;
  // a zig-zag: two inclined segments end to end, in series
  const std::vector<CrackSegment> zigzag = {from_to(-0.2, kY1, 0.1, ym),
                                            from_to(0.1, ym, -0.1, kY0)};
  const double zz = (zigzag[0].length + zigzag[1].length) / kT;
  // a Y: a stem from the top face, two branches from its end (a V) to the bottom face
  const std::vector<CrackSegment> y = {from_to(0.0, kY1, 0.0, ym), from_to(0.0, ym, -0.3, kY0),
                                       from_to(0.0, ym, 0.3, kY0)};
  const double yr = y[0].length / kT + 1.0 / (kT / y[1].length + kT / y[2].length);
  // a T: a stem from the bottom face to the middle of a bar, legs from its ends to the top
  const std::vector<CrackSegment> t = {from_to(0.0, kY0, 0.0, ym), from_to(-0.4, ym, 0.4, ym),
                                       from_to(-0.4, ym, -0.4, kY1), from_to(0.4, ym, 0.4, kY1)};
  const double tr = ym / kT + (0.4 + (kY1 - ym)) / (2.0 * kT);
  // an X: two straight cracks crossing at mid-depth
  const std::vector<CrackSegment> x = {across(45.0, 0.0), across(135.0, 0.0)};
  const double xr = 1.0 / (2.0 * kT * std::sin(kPi / 4.0) / kH);
  for (const auto& [cracks, R, name] : {std::tuple{zigzag, zz, "zig-zag"}, std::tuple{y, yr, "V"},
                                        std::tuple{t, tr, "T"}, std::tuple{x, xr, "X"}}) {
    const double exact = with_resistance(R);
    const double coarse = solve_barrier_flow(kCoarse, kClay, cracks, 0, 0).k_eq;
    const double fine = solve_barrier_flow(kFine, kClay, cracks, 0, 0).k_eq;
    EXPECT_NEAR(coarse, exact, 0.05 * exact) << name;
    EXPECT_NEAR(fine, exact, 0.05 * exact) << name;
    EXPECT_NEAR(fine, coarse, 0.05 * coarse) << name;
  }
}

TEST(BarrierFlow, ACrackShortOfTheBottomIsBoundedByTheIntactClay) {
  // open 1 mm from the top face to a depth d: the water still crosses H - d of intact clay,
  // so k < k_eq <= k / (1 - d / H), whereas the same crack through the layer gives 1e5 k
  for (double d : {0.25 * kH, 0.5 * kH, 0.75 * kH})
    for (const FlowGrid& g : {kCoarse, kFine}) {
      const CrackSegment c = from_to(0.01, kY1, 0.01, kY1 - d, 1e-3);
      const double k = solve_barrier_flow(g, kClay, {c}, 0, 0).k_eq;
      EXPECT_GT(k, kClay) << d;
      EXPECT_LE(k, kClay / (1.0 - d / kH)) << d;
    }
  const double through =
      solve_barrier_flow(kFine, kClay, {from_to(0.01, kY1, 0.01, kY0, 1e-3)}, 0, 0).k_eq;
  EXPECT_GT(through, 1e4 * kClay);
}

TEST(BarrierFlow, CracksAlongTheFacesLeaveTheClay) {
  for (const FlowGrid& g : {kCoarse, kFine})
    for (double y : {kY1, 0.6 * kH, 0.5 * kH, kY0}) {
      const FlowResult r = solve_barrier_flow(g, kClay, {from_to(kX0, y, kX1, y, 1e-3)}, 0, 0);
      EXPECT_NEAR(r.k_eq, kClay, 0.01 * kClay) << y;
    }
}

TEST(BarrierFlow, ClosedCracksAndBadGridsAreHandled) {
  const FlowResult r = solve_barrier_flow(kFine, kClay, {from_to(0, kY1, 0, kY0, 0.0)}, 0, 0);
  EXPECT_NEAR(r.k_eq, kClay, 1e-6 * kClay);
  EXPECT_TRUE(r.network.pieces.empty());
  // a segment shorter than the join tolerance beside a through crack: no channel of its own
  const std::vector<CrackSegment> tiny = {from_to(0.3, 0.2, 0.3001, 0.2001), across(90.0, 0.0)};
  const double exact = kClay + kT / kW;
  EXPECT_NEAR(solve_barrier_flow(kFine, kClay, tiny, 0, 0).k_eq, exact, 0.05 * exact);
  EXPECT_THROW(solve_barrier_flow({0, 0, 0, 1, 1, 1}, kClay, {}, 0, 0), std::invalid_argument);
  EXPECT_THROW(solve_barrier_flow(kFine, 0.0, {}, 0, 0), std::invalid_argument);
}

TEST(BarrierFlow, TheLayerUnderTheBarrierIsInSeriesAndWaterIsConserved) {
  // 0.9 m of silty sand (1e-5 m/s) under the clay: k_eq = H / (H / k + Hs (k / ks)... ) per
  // unit head over both, Q = W / (H / k + Hs / ks)
  FlowOptions o;
  o.below = {0.9, 1e-5, 0.0, 0};
  for (double ks : {1e-5, 1e-8}) {
    o.below.conductivity = ks;
    const FlowResult r = solve_barrier_flow(kFine, kClay, {}, o);
    const double q = kW / (kH / kClay + 0.9 / ks);
    EXPECT_NEAR(r.q_total, q, 1e-6 * q) << ks;
  }
  // a through crack draining into the sand: what enters at the top leaves at the base
  o.below.conductivity = 1e-5;
  const FlowResult c = solve_barrier_flow(kFine, kClay, {across(60.0, 0.0)}, o);
  const FlowResult drained = solve_barrier_flow(kFine, kClay, {across(60.0, 0.0)}, 0, 0);
  EXPECT_GT(c.q_network_in, 0.9 * c.q_total);
  EXPECT_LT(c.q_total, drained.q_total);  // the sand takes part of the head
  EXPECT_GT(c.q_total, 0.3 * drained.q_total);
  // a gap under the clay (a channel along its bottom face) spreads a crack's water over the
  // sand: the leak rises
  std::vector<CrackSegment> gap = {from_to(0.0, kY1, 0.0, kY0), from_to(-1.0, kY0, 1.0, kY0, 1e-3)};
  o.below.conductivity = 1e-7;
  const double without_gap = solve_barrier_flow(kFine, kClay, {gap[0]}, o).q_total;
  const double with_gap = solve_barrier_flow(kFine, kClay, gap, o).q_total;
  EXPECT_GT(with_gap, 1.5 * without_gap);
}

TEST(BarrierFlow, TheSameCracksGiveTheSameBits) {
  const std::vector<CrackSegment> c = {across(37.0, 0.1), across(120.0, -0.3),
                                       from_to(-0.5, kY1, -0.45, 0.1)};
  const FlowResult a = solve_barrier_flow(kFine, kClay, c, -0.5, 0.5);
  const FlowResult b = solve_barrier_flow(kFine, kClay, c, -0.5, 0.5);
  EXPECT_EQ(a.k_eq, b.k_eq);
  EXPECT_EQ(a.head, b.head);
  EXPECT_EQ(a.piece_flow, b.piece_flow);
}

TEST(SealLigament, ACrackShortOfTheBottomIsHeldByWhatIsLeft) {
  // a vertical crack from the top face to 0.3 m: 6 cm of intact clay under it; cracking it
  // gives the through crack's k + T / W
  for (const FlowGrid& g : {kCoarse, kFine}) {
    const std::vector<CrackSegment> c = {from_to(0.01, kY1, 0.01, 0.06)};
    const FlowResult r = solve_barrier_flow(g, kClay, c, 0, 0);
    const SealLigament s = seal_ligament(r, g, kClay, c, {});
    EXPECT_NEAR(s.length_m, 0.06, 1e-9);
    ASSERT_EQ(s.stretches.size(), 1u);
    EXPECT_NEAR(s.stretches[0].y0, 0.06, 1e-9);
    EXPECT_NEAR(s.stretches[0].y1, kY0, 1e-9);
    EXPECT_FALSE(s.cracked_through);
    EXPECT_NEAR(s.aperture_m, kA, 1e-12);
    const double exact = kClay + kT / kW;
    EXPECT_NEAR(s.k_eq_without, exact, 0.05 * exact);
  }
}

TEST(SealLigament, TwoCracksFromTheTwoFacesAreHeldByTheClayBetweenTheirTips) {
  // from the top to (0, 0.2) and from the bottom to (0.08, 0.14): 10 cm between the tips
  const std::vector<CrackSegment> c = {from_to(0.0, kY1, 0.0, 0.2), from_to(0.08, kY0, 0.08, 0.14)};
  const FlowResult r = solve_barrier_flow(kFine, kClay, c, 0, 0);
  const SealLigament s = seal_ligament(r, kFine, kClay, c, {});
  EXPECT_NEAR(s.length_m, 0.1, 1e-9);
  EXPECT_GT(s.k_eq_without, 10.0 * r.k_eq);
  // searched up to 0.12 m apart: the same; up to 0.05 m: an upper bound of at least that (here
  // straight down from the upper crack's tip, 0.2 m)
  EXPECT_NEAR(seal_ligament(r, kFine, kClay, c, {}, false, 0.12).length_m, 0.1, 1e-9);
  EXPECT_NEAR(seal_ligament(r, kFine, kClay, c, {}, false, 0.05).length_m, 0.2, 1e-9);
  // no crack: the whole layer holds; a through crack: nothing does
  const SealLigament intact =
      seal_ligament(solve_barrier_flow(kFine, kClay, {}, 0, 0), kFine, kClay, {}, {});
  EXPECT_NEAR(intact.length_m, kH, 1e-12);
  EXPECT_LT(intact.k_eq_without, 0.0);
  // a crack of 1 micrometre carries less than a cell's width of clay: no path for the water
  const std::vector<CrackSegment> thin = {from_to(0.0, kY1, 0.0, 0.02, 1e-6)};
  const SealLigament hairline =
      seal_ligament(solve_barrier_flow(kFine, kClay, thin, 0, 0), kFine, kClay, thin, {});
  EXPECT_NEAR(hairline.length_m, kH, 1e-12);
  const std::vector<CrackSegment> t = {across(70.0, 0.0)};
  const SealLigament through =
      seal_ligament(solve_barrier_flow(kFine, kClay, t, 0, 0), kFine, kClay, t, {});
  EXPECT_TRUE(through.cracked_through);
  EXPECT_EQ(through.length_m, 0.0);
}

TEST(HydraulicAperture, RatioCapAndBartonBandisClosure) {
  const HydraulicApertureLaw gap{1.0, 0.0, 0.0};
  EXPECT_EQ(gap(2e-3, 5e4), 2e-3);
  EXPECT_EQ(gap(-1e-3, 0.0), 0.0);
  const HydraulicApertureLaw capped{0.5, 43e-6, 0.0};
  EXPECT_DOUBLE_EQ(capped(60e-6, 0.0), 30e-6);
  EXPECT_DOUBLE_EQ(capped(1e-2, 0.0), 43e-6);
  // Barton-Bandis with the largest closure the aperture: a / (1 + sigma / (K_ni a)); half
  // closed at sigma = K_ni a, open under tension
  const HydraulicApertureLaw closing{1.0, 43e-6, 2e4};
  EXPECT_DOUBLE_EQ(closing(1e-2, 2e4), 21.5e-6);
  EXPECT_DOUBLE_EQ(closing(1e-2, -1e4), 43e-6);
}
