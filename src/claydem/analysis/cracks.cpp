#include "claydem/analysis/cracks.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace claydem::analysis {

namespace {
struct UnionFind {
  std::vector<int> parent;
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
};
}  // namespace

Cracks find_cracks(const std::vector<Failure>& f, double link, int64_t min_bonds, double bottom,
                   double top, double dmean) {
  Cracks out;
  UnionFind uf;
  uf.parent.resize(f.size());
  std::vector<int> count(f.size(), 1), first(f.size());
  std::vector<double> ymin(f.size()), ymax(f.size());
  for (size_t k = 0; k < f.size(); ++k) {
    uf.parent[k] = static_cast<int>(k);
    first[k] = static_cast<int>(k);
    ymin[k] = ymax[k] = f[k].y;
    for (size_t m = 0; m < k; ++m) {
      if (std::hypot(f[k].x - f[m].x, f[k].y - f[m].y) >= link) continue;
      int a = uf.find(static_cast<int>(k)), b = uf.find(static_cast<int>(m));
      if (a == b) continue;
      if (a < b) std::swap(a, b);
      uf.parent[a] = b;
      count[b] += count[a];
      first[b] = std::min(first[b], first[a]);
      ymin[b] = std::min(ymin[b], ymin[a]);
      ymax[b] = std::max(ymax[b], ymax[a]);
    }
    const int root = uf.find(static_cast<int>(k));
    if (out.first < 0 && count[root] >= min_bonds) {
      out.first = first[root];
      out.first_confirmed = f[k].disp;
    }
    if (out.through < 0.0 && count[root] >= min_bonds && ymin[root] - bottom < dmean &&
        top - ymax[root] < dmean)
      out.through = f[k].disp;
  }
  out.crack_of.resize(f.size());
  const double thick = top - bottom;
  for (size_t k = 0; k < f.size(); ++k) {
    const int root = uf.find(static_cast<int>(k));
    out.crack_of[k] = count[root] >= min_bonds ? root : -1;
    if (root == static_cast<int>(k) && count[k] >= min_bonds) {
      ++out.count;
      out.depth_ratio =
          std::max(out.depth_ratio, std::min(1.0, (ymax[k] - ymin[k] + dmean) / thick));
    }
  }
  return out;
}

}  // namespace claydem::analysis
