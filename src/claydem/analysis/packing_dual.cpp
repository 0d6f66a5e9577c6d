#include "claydem/analysis/packing_dual.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace claydem::analysis {

int32_t PackingDual::find(int32_t a, int32_t b) const {
  if (a > b) std::swap(a, b);
  const auto it = std::lower_bound(edges.begin(), edges.end(), std::pair{a, b},
                                   [](const Edge& e, const std::pair<int32_t, int32_t>& k) {
                                     return e.a < k.first || (e.a == k.first && e.b < k.second);
                                   });
  return it != edges.end() && it->a == a && it->b == b ? static_cast<int32_t>(it - edges.begin())
                                                       : -1;
}

namespace {

// The Delaunay triangles of the points (Qhull: "d" Delaunay, "Qt" triangulated output, "Qbb"
// scaled last coordinate, "Qc" coplanar points kept, "Qz" a point at infinity for cocircular
// input such as a lattice).
std::vector<std::array<int32_t, 3>> delaunay(const std::vector<double>& x,
                                             const std::vector<double>& y) {
  std::vector<std::array<int32_t, 3>> out;
  const int n = static_cast<int>(x.size());
  if (n < 3) return out;
  std::vector<coordT> pts(2 * static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    pts[2 * k] = x[k];
    pts[2 * k + 1] = y[k];
  }
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, stderr);
  char flags[] = "qhull d Qt Qbb Qc Qz";
  const int code = qh_new_qhull(qh, 2, n, pts.data(), False, flags, nullptr, stderr);
  if (code == 0) {
    facetT* facet;
    FORALLfacets {
      if (facet->upperdelaunay) continue;
      std::array<int32_t, 3> t{-1, -1, -1};
      int m = 0;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) {
        if (m < 3) t[m] = qh_pointid(qh, vertex->point);
        ++m;
      }
      if (m == 3 && t[0] >= 0 && t[1] >= 0 && t[2] >= 0 && t[0] < n && t[1] < n && t[2] < n) {
        std::sort(t.begin(), t.end());
        out.push_back(t);
      }
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (code != 0)
    throw std::runtime_error("packing_dual: Qhull could not triangulate the packing (code " +
                             std::to_string(code) + ")");
  std::sort(out.begin(), out.end());  // (Qhull's facet order is its own)
  return out;
}

}  // namespace

PackingDual packing_dual(const std::vector<double>& x, const std::vector<double>& y,
                         const std::vector<double>& r, double max_edge_ratio) {
  PackingDual d;
  auto near = [&](int32_t a, int32_t b) {
    return std::hypot(x[b] - x[a], y[b] - y[a]) <= max_edge_ratio * (r[a] + r[b]);
  };
  for (const auto& t : delaunay(x, y))
    if (near(t[0], t[1]) && near(t[1], t[2]) && near(t[0], t[2])) d.triangles.push_back(t);
  struct Half {
    int32_t a, b, t;
  };
  std::vector<Half> half;
  half.reserve(3 * d.triangles.size());
  for (size_t k = 0; k < d.triangles.size(); ++k) {
    const auto& t = d.triangles[k];
    const int32_t tk = static_cast<int32_t>(k);
    half.push_back({t[0], t[1], tk});
    half.push_back({t[1], t[2], tk});
    half.push_back({t[0], t[2], tk});
    d.cx.push_back((x[t[0]] + x[t[1]] + x[t[2]]) / 3.0);
    d.cy.push_back((y[t[0]] + y[t[1]] + y[t[2]]) / 3.0);
  }
  std::sort(half.begin(), half.end(), [](const Half& p, const Half& q) {
    return p.a != q.a ? p.a < q.a : p.b != q.b ? p.b < q.b : p.t < q.t;
  });
  for (size_t k = 0; k < half.size();) {
    PackingDual::Edge e{half[k].a, half[k].b, half[k].t, -1};
    size_t m = k + 1;
    if (m < half.size() && half[m].a == e.a && half[m].b == e.b) e.t1 = half[m++].t;
    while (m < half.size() && half[m].a == e.a && half[m].b == e.b) ++m;  // (cannot happen)
    d.edges.push_back(e);
    k = m;
  }
  return d;
}

}  // namespace claydem::analysis
