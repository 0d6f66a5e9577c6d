// analysis::solve_barrier_flow against closed forms: the intact layer, one and two straight
// cracks across it (cubic law), a crack parallel to the faces, a crack that stops short of
// the bottom face.
#include <gtest/gtest.h>

#include "claydem/analysis/barrier_flow.h"

using namespace claydem::analysis;

namespace {
const FlowGrid kLayer{-3.0, 0.3, 3.0, 0.8, 240, 20};  // 6 m wide, 0.5 m thick, cells 2.5 cm
constexpr double kClay = 1e-9;                        // m/s
constexpr double kW = 6.0, kH = 0.5;

CrackSegment vertical(double x, double y_lo, double y_hi, double a) {
  return {x, 0.5 * (y_lo + y_hi), 0.0, 1.0, y_hi - y_lo, a};
}
}  // namespace

TEST(BarrierFlow, CubicLaw) {
  // rho g a^3 / (12 mu) for a = 0.1 mm: 998.2 * 9.81 * 1e-12 / 1.2024e-2
  EXPECT_NEAR(cubic_law_transmissivity(1e-4), 998.2 * 9.81 * 1e-12 / (12 * 1.002e-3), 1e-20);
}

TEST(BarrierFlow, IntactLayerIsTheClay) {
  const FlowResult r = solve_barrier_flow(kLayer, kClay, {}, -1.0, 1.0);
  EXPECT_NEAR(r.k_eq, kClay, 0.01 * kClay);
  // the flow per metre for 1 m of head: k W / H; a third of it under the middle 2 m
  EXPECT_NEAR(r.q_total, kClay * kW / kH, 1e-3 * kClay * kW / kH);
  EXPECT_NEAR(r.q_window / r.q_total, 2.0 / 6.0, 1e-9);
}

TEST(BarrierFlow, ThroughCracksAddTheCubicLawTerm) {
  const double a = 1e-4;  // 0.1 mm: T / W = 1.36e-7 m/s, 136 x the clay
  const double term = cubic_law_transmissivity(a) / kW;
  const FlowResult one = solve_barrier_flow(kLayer, kClay, {vertical(0.01, 0.3, 0.8, a)}, -1, 1);
  EXPECT_NEAR(one.k_eq, kClay + term, 0.05 * (kClay + term));
  const FlowResult two = solve_barrier_flow(
      kLayer, kClay, {vertical(0.01, 0.3, 0.8, a), vertical(1.51, 0.3, 0.8, a)}, -1, 1);
  EXPECT_NEAR(two.k_eq - kClay, 2.0 * (one.k_eq - kClay), 0.05 * 2.0 * (one.k_eq - kClay));
  // the crack at x = 0.01 is over the window, the one at 1.51 is not
  EXPECT_GT(two.q_window, 0.4 * two.q_total);
  EXPECT_LT(two.q_window, 0.6 * two.q_total);
}

TEST(BarrierFlow, CrackParallelToTheFacesChangesLittle) {
  const CrackSegment flat{0.0, 0.55, 1.0, 0.0, 4.0, 1e-3};  // 4 m long, 1 mm open
  const FlowResult r = solve_barrier_flow(kLayer, kClay, {flat}, -1, 1);
  EXPECT_NEAR(r.k_eq, kClay, 0.01 * kClay);
}

TEST(BarrierFlow, ACrackShortOfTheBottomIsBoundedByTheIntactClay) {
  // open 1 mm (T / W = 1.4e-4 m/s) from the top face to half the depth: the water still
  // has 0.25 m of intact clay to pass, so k_eq <= k_clay / (1 - 0.5) = 2 k_clay, whereas
  // the same crack through the layer gives 1.4e5 k_clay
  const double a = 1e-3;
  const FlowResult half = solve_barrier_flow(kLayer, kClay, {vertical(0.01, 0.55, 0.8, a)}, -1, 1);
  const FlowResult through =
      solve_barrier_flow(kLayer, kClay, {vertical(0.01, 0.3, 0.8, a)}, -1, 1);
  EXPECT_GT(half.k_eq, kClay);
  EXPECT_LE(half.k_eq, 2.0 * kClay);
  EXPECT_GT(through.k_eq, 1e4 * half.k_eq);
}

TEST(BarrierFlow, ClosedCracksAndBadGridsAreHandled) {
  const FlowResult r = solve_barrier_flow(kLayer, kClay, {vertical(0.0, 0.3, 0.8, 0.0)}, -1, 1);
  EXPECT_NEAR(r.k_eq, kClay, 0.01 * kClay);
  EXPECT_THROW(solve_barrier_flow({0, 0, 0, 1, 1, 1}, kClay, {}, 0, 0), std::invalid_argument);
  EXPECT_THROW(solve_barrier_flow(kLayer, 0.0, {}, 0, 0), std::invalid_argument);
}
