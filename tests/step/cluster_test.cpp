// Rigid clusters: exact union mass properties and rigid motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "claydem/core/clusters.h"
#include "test_util.h"

namespace claydem {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(DiscSegment, HalfDiscAndFullDisc) {
  const double R = 0.3;
  const auto half = core::disc_segment(R, 0.0);
  EXPECT_NEAR(half.area, 0.5 * kPi * R * R, 1e-15);
  EXPECT_NEAR(half.first_moment_x, 2.0 / 3.0 * R * R * R, 1e-15);
  EXPECT_NEAR(half.polar_moment, 0.25 * kPi * R * R * R * R, 1e-15);
  const auto most = core::disc_segment(R, -0.1);
  const auto rest = core::disc_segment(R, 0.1);
  EXPECT_NEAR(most.area + rest.area, kPi * R * R, 1e-15);
}

// Midpoint-rule integration over a fine grid of the union of discs.
core::AreaProps numeric_union(const std::vector<core::DiscShape>& d, int n) {
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (const auto& c : d) {
    xmin = std::min(xmin, c.centre.x - c.r);
    xmax = std::max(xmax, c.centre.x + c.r);
    ymin = std::min(ymin, c.centre.y - c.r);
    ymax = std::max(ymax, c.centre.y + c.r);
  }
  const double hx = (xmax - xmin) / n, hy = (ymax - ymin) / n;
  double A = 0, Sx = 0, Sy = 0, J = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const double x = xmin + (a + 0.5) * hx, y = ymin + (b + 0.5) * hy;
      bool in = false;
      for (const auto& c : d) in |= core::norm2(core::Vec2{x, y} - c.centre) < c.r * c.r;
      if (!in) continue;
      A += hx * hy;
      Sx += x * hx * hy;
      Sy += y * hx * hy;
      J += (x * x + y * y) * hx * hy;
    }
  core::AreaProps p;
  p.area = A;
  p.centroid = {Sx / A, Sy / A};
  p.polar_moment = J - A * core::norm2(p.centroid);
  return p;
}

TEST(ClusterMass, OverlappingPairMatchesNumericUnion) {
  // The paper's sand grain: diameters D and 0.9 D, here overlapping by a third of D.
  const double D = 0.02;
  const std::vector<core::DiscShape> d = {{{0.0, 0.0}, D / 2}, {{0.6 * D, 0.2 * D}, 0.45 * D}};
  const auto exact = core::union_of_discs(d);
  const auto num = numeric_union(d, 3000);
  EXPECT_NEAR(exact.area / num.area, 1.0, 2e-4);
  EXPECT_NEAR(exact.centroid.x, num.centroid.x, 1e-5 * D);
  EXPECT_NEAR(exact.centroid.y, num.centroid.y, 1e-5 * D);
  EXPECT_NEAR(exact.polar_moment / num.polar_moment, 1.0, 5e-4);
  // and the overlap really was removed: less than the sum of the two discs
  EXPECT_LT(exact.area, kPi * (0.25 + 0.2025) * D * D * 0.97);
}

TEST(ClusterMass, TouchingPairIsParallelAxisSum) {
  const double r1 = 0.01, r2 = 0.009;
  const std::vector<core::DiscShape> d = {{{0.0, 0.0}, r1}, {{r1 + r2, 0.0}, r2}};
  const auto p = core::union_of_discs(d);
  const double a1 = kPi * r1 * r1, a2 = kPi * r2 * r2, A = a1 + a2;
  const double cx = a2 * (r1 + r2) / A;
  const double J =
      0.5 * a1 * r1 * r1 + a1 * cx * cx + 0.5 * a2 * r2 * r2 + a2 * (r1 + r2 - cx) * (r1 + r2 - cx);
  EXPECT_NEAR(p.area / A, 1.0, 1e-13);
  EXPECT_NEAR(p.centroid.x, cx, 1e-15);
  EXPECT_NEAR(p.polar_moment / J, 1.0, 1e-12);
}

TEST(ClusterMass, RejectsContainedDisc) {
  EXPECT_THROW(core::union_of_discs({{{0, 0}, 1.0}, {{0.1, 0}, 0.5}}), std::invalid_argument);
}

TEST(ClusterMotion, FallingSpinningClusterKeepsItsShape) {
  auto s = test::make_sim(1e7, 1e7, 0.5);
  s.settings.gravity = {0.0, -9.81};
  const double D = 0.02;
  const int32_t b = s.add_cluster({{{0.0, 1.0}, D / 2}, {{0.8 * D, 1.0}, 0.45 * D}}, 2000.0, 0);
  s.clusters.omega[b] = 30.0;
  s.clusters.vx[b] = 0.3;
  s.walls.push_back(test::line_wall({0, 0.9}, {0, 1}));  // it lands and tumbles
  s.settings.dt = s.estimate_timestep(0.2);
  const double d0 = 0.8 * D;
  double worst = 0.0;
  const double y0 = s.clusters.y[b];
  // free fall phase follows g (leapfrog is exact for constant force up to the half step)
  s.run(100);
  const double t = s.time;
  EXPECT_NEAR(s.clusters.y[b], y0 - 0.5 * 9.81 * t * t, 9.81 * t * s.settings.dt);
  for (int k = 0; k < 30000; ++k) {
    s.step();
    const double d =
        std::hypot(s.particles.x[1] - s.particles.x[0], s.particles.y[1] - s.particles.y[0]);
    worst = std::max(worst, std::abs(d - d0) / d0);
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(s.clusters.y[b], 0.9 + D);  // it did reach the floor
  EXPECT_GT(s.clusters.y[b], 0.9);
}

// A cloud of clusters only (800 member discs: the integration's blocks of 256 particles hold
// no free body, and its leapfrog skips them) falls freely: every body follows g, its members
// sit on it exactly, move with it, and the neighbour lists are rebuilt as often as the
// bodies' displacement (not a member's stale one) asks: once per half skin of fall.
TEST(ClusterMotion, CloudOfClustersOnlyFallsAndRebuildsByItsDisplacement) {
  auto s = test::make_sim(1e7, 1e7, 0.5);
  s.settings.gravity = {0.0, -9.81};
  const double D = 0.02;
  for (int k = 0; k < 400; ++k) {
    const double x = 0.05 * (k % 20), y = 1.0 + 0.05 * (k / 20);
    s.add_cluster({{{x, y}, D / 2}, {{x + 0.8 * D, y}, 0.45 * D}}, 2000.0, 0);
    s.clusters.omega.back() = 0.2 * (k % 7) - 0.6;
  }
  s.settings.skin = 0.002;
  s.settings.dt = s.estimate_timestep(0.2);
  const std::vector<double> y0 = s.clusters.y;
  s.run(2000);
  const double t = s.time, fall = 0.5 * 9.81 * t * t;
  const auto& cl = s.clusters;
  const auto& p = s.particles;
  for (size_t b = 0; b < cl.size(); ++b) {
    EXPECT_NEAR(cl.y[b], y0[b] - fall, 9.81 * t * s.settings.dt);
    const double cs = std::cos(cl.theta[b]), sn = std::sin(cl.theta[b]);
    for (int32_t m = cl.first[b]; m < cl.first[b] + cl.count[b]; ++m) {
      const int32_t i = cl.member_particle[m];
      const double ox = cs * cl.member_dx[m] - sn * cl.member_dy[m];
      const double oy = sn * cl.member_dx[m] + cs * cl.member_dy[m];
      EXPECT_DOUBLE_EQ(p.x[i], cl.x[b] + ox);
      EXPECT_DOUBLE_EQ(p.y[i], cl.y[b] + oy);
      EXPECT_DOUBLE_EQ(p.vy[i], cl.vy[b] + cl.omega[b] * ox);
      EXPECT_EQ(p.omega[i], cl.omega[b]);
    }
  }
  // the first build, then one per half skin of fall (the spin adds a little to the
  // members' displacement: at most one more)
  const double per_half_skin = fall / (0.5 * s.settings.skin);
  ASSERT_GT(per_half_skin, 5.0);
  EXPECT_GE(s.rebuilds, static_cast<int64_t>(per_half_skin));
  EXPECT_LE(s.rebuilds, static_cast<int64_t>(per_half_skin) + 2);
}

// The engine sorts its clusters by their members' place in the (cell-ordered) particle
// arrays at a reordering rebuild: every cluster keeps its members, shape and motion, the
// body indices follow, and a bed of clusters made in random order continues the same
// whether or not it was sorted (clusters are integrated independently).
TEST(ClusterOrder, SortedByMembersWithBodiesAndMotionKept) {
  const auto make = [](int reorder_every) {
    auto s = test::make_sim(1e7, 1e7, 0.5);
    s.settings.gravity = {0.0, -9.81};
    s.settings.reorder_every = reorder_every;
    const double D = 0.02;
    // 60 clusters on a grid, made in a scrambled order (k * 37 mod 60)
    for (int k = 0; k < 60; ++k) {
      const int c = (k * 37) % 60;
      const double x = 0.05 * (c % 10), y = 0.03 + 0.05 * (c / 10);
      s.add_cluster({{{x, y}, D / 2}, {{x + 0.8 * D, y}, 0.45 * D}}, 2000.0, 0);
      s.clusters.vx.back() = 0.01 * (k % 7);
      s.clusters.omega.back() = 0.5 * (k % 5);
    }
    s.walls.push_back(test::line_wall({0, 0}, {0, 1}));
    s.settings.skin = 0.002;
    s.settings.dt = s.estimate_timestep(0.2);
    return s;
  };
  auto sorted = make(1);    // reorders (particles by cell, then clusters) at every rebuild
  auto unsorted = make(0);  // never reorders
  for (int k = 0; k < 3000; ++k) {
    sorted.step();
    unsorted.step();
  }
  const auto& cl = sorted.clusters;
  const auto& p = sorted.particles;
  ASSERT_EQ(cl.size(), 60u);
  for (size_t b = 0; b < cl.size(); ++b) {
    if (b > 0) {
      EXPECT_LT(cl.member_particle[cl.first[b - 1]], cl.member_particle[cl.first[b]]);
    }
    const double cs = std::cos(cl.theta[b]), sn = std::sin(cl.theta[b]);
    for (int32_t m = cl.first[b]; m < cl.first[b] + cl.count[b]; ++m) {
      const int32_t i = cl.member_particle[m];
      EXPECT_EQ(p.body[i], static_cast<int32_t>(b));
      EXPECT_DOUBLE_EQ(p.x[i], cl.x[b] + cs * cl.member_dx[m] - sn * cl.member_dy[m]);
      EXPECT_DOUBLE_EQ(p.y[i], cl.y[b] + sn * cl.member_dx[m] + cs * cl.member_dy[m]);
    }
  }
  EXPECT_GT(sorted.rebuilds, 1);
  // the same motion as the never-sorted bed, disc by disc (matched by id)
  const auto& q = unsorted.particles;
  std::vector<int32_t> at(q.size());
  for (size_t i = 0; i < q.size(); ++i) at[q.id[i]] = static_cast<int32_t>(i);
  double worst = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    const int32_t j = at[p.id[i]];
    worst = std::max({worst, std::abs(p.x[i] - q.x[j]), std::abs(p.y[i] - q.y[j])});
  }
  EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace claydem
