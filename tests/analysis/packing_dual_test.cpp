// analysis::packing_dual on a hexagonal packing of equal discs, where the closed forms are
// known: (rows - 1)(2 n - 2) triangles between rows of n discs, every interior face shared by
// two triangles whose centroids lie d / sqrt(3) apart (the face between two touching discs of
// a hexagonal packing) on the perpendicular bisector of the two discs; a disc far from the
// packing makes no void.
#include <gtest/gtest.h>

#include <cmath>

#include "claydem/analysis/packing_dual.h"

using namespace claydem::analysis;

namespace {
struct Packing {
  std::vector<double> x, y, r;
};
Packing hexagonal(int n, int rows, double d) {
  Packing p;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < n; ++i) {
      p.x.push_back(d * (i + 0.5 * (j % 2)));
      p.y.push_back(d * std::sqrt(3.0) / 2.0 * j);
      p.r.push_back(0.5 * d);
    }
  return p;
}
}  // namespace

TEST(PackingDual, HexagonalPackingHasItsClosedForms) {
  const int n = 12, rows = 7;
  const double d = 0.02;
  const Packing p = hexagonal(n, rows, d);
  const PackingDual dual = packing_dual(p.x, p.y, p.r);
  EXPECT_EQ(dual.triangles.size(), static_cast<size_t>((rows - 1) * (2 * n - 2)));
  int interior = 0;
  for (const auto& e : dual.edges) {
    const double len = std::hypot(p.x[e.b] - p.x[e.a], p.y[e.b] - p.y[e.a]);
    EXPECT_NEAR(len, d, 1e-12);  // only touching neighbours are faces
    if (e.t1 < 0) continue;
    ++interior;
    const double cx = dual.cx[e.t1] - dual.cx[e.t0], cy = dual.cy[e.t1] - dual.cy[e.t0];
    EXPECT_NEAR(std::hypot(cx, cy), d / std::sqrt(3.0), 1e-12);
    // across the face: perpendicular to the two discs' line
    EXPECT_NEAR(cx * (p.x[e.b] - p.x[e.a]) + cy * (p.y[e.b] - p.y[e.a]), 0.0, 1e-15);
  }
  // three faces a triangle, the interior ones counted twice
  EXPECT_EQ(3 * dual.triangles.size(), dual.edges.size() + interior);
  for (size_t k = 0; k < dual.edges.size(); ++k)
    EXPECT_EQ(dual.find(dual.edges[k].b, dual.edges[k].a), static_cast<int32_t>(k));
  EXPECT_EQ(dual.find(0, static_cast<int32_t>(p.x.size()) - 1), -1);
}

TEST(PackingDual, ADiscFarFromThePackingMakesNoVoidAndTheResultIsRepeatable) {
  Packing p = hexagonal(6, 4, 0.02);
  const size_t voids = packing_dual(p.x, p.y, p.r).triangles.size();
  p.x.push_back(0.05);
  p.y.push_back(0.5);
  p.r.push_back(0.01);
  const PackingDual a = packing_dual(p.x, p.y, p.r), b = packing_dual(p.x, p.y, p.r);
  EXPECT_EQ(a.triangles.size(), voids);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.cx, b.cx);
  EXPECT_TRUE(packing_dual({0.0, 1.0}, {0.0, 0.0}, {0.5, 0.5}).edges.empty());
}
