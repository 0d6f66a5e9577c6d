#include "claydem/analysis/crack_network.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "claydem/analysis/hydraulic_aperture.h"

namespace claydem::analysis {

int CellGrid::cell_of(double x, double y) const {
  const int ny = rows();
  if (nx < 1 || ny < 1 || x < x0 || x > x1 || y < row_y.front() || y > row_y.back()) return -1;
  const int i = std::min(nx - 1, static_cast<int>(std::floor((x - x0) / dx())));
  const int j = std::min(
      ny - 1,
      static_cast<int>(std::upper_bound(row_y.begin(), row_y.end(), y) - row_y.begin()) - 1);
  return j * nx + i;
}

namespace {

struct Seg {
  double ax, ay, ux, uy, L, T;
  int32_t index;
};
struct Node {
  double s;
  int32_t pid;
};

struct UnionFind {
  std::vector<int32_t> parent;
  int32_t add() {
    parent.push_back(static_cast<int32_t>(parent.size()));
    return parent.back();
  }
  int32_t find(int32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(int32_t a, int32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the older point stays the root
  }
};

// Liang-Barsky: the part of p + s d, s in [0, 1], inside the box.
bool clip(double px, double py, double dx, double dy, double x0, double y0, double x1, double y1,
          double& s0, double& s1) {
  s0 = 0.0;
  s1 = 1.0;
  const double p[4] = {-dx, dx, -dy, dy}, q[4] = {px - x0, x1 - px, py - y0, y1 - py};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
      continue;
    }
    const double r = q[k] / p[k];
    if (p[k] < 0.0)
      s0 = std::max(s0, r);
    else
      s1 = std::min(s1, r);
  }
  return s1 > s0;
}

double cross(double ax, double ay, double bx, double by) {
  return ax * by - ay * bx;
}

// The network being built: its points (joined by a union-find), the segments clipped to
// the box, and the nodes along each segment.
struct Builder {
  double x0, y0, x1, y1;  // the box
  double tol;             // the join tolerance
  UnionFind uf;
  std::vector<double> px, py;  // point positions by id
  std::vector<Seg> segs;
  std::vector<std::vector<Node>> nodes;

  // A new point at (x, y): its id.
  int32_t new_point(double x, double y) {
    px.push_back(x);
    py.push_back(y);
    return uf.add();
  }
  void add_segments(const std::vector<CrackSegment>& segments);
  void join_segments();
  void add_cell_crossings(const CellGrid& grid);
  std::vector<NetworkPiece> pieces(const CellGrid& grid);
  CrackNetwork numbered(const std::vector<NetworkPiece>& raw);
};

// The open segments clipped to the box, their ends near the top or bottom face snapped onto
// it; each with a point at either end.
void Builder::add_segments(const std::vector<CrackSegment>& segments) {
  for (size_t k = 0; k < segments.size(); ++k) {
    const CrackSegment& c = segments[k];
    const double tn = std::hypot(c.tx, c.ty);
    if (!(c.aperture > 0.0) || !(c.length > 0.0) || !(tn > 0.0)) continue;
    const double ux = c.tx / tn, uy = c.ty / tn;
    double ax = c.x - 0.5 * c.length * ux, ay = c.y - 0.5 * c.length * uy;
    double bx = c.x + 0.5 * c.length * ux, by = c.y + 0.5 * c.length * uy;
    double s0 = 0.0, s1 = 1.0;
    if (!clip(ax, ay, bx - ax, by - ay, x0, y0, x1, y1, s0, s1)) continue;
    const double ex = bx - ax, ey = by - ay;
    bx = ax + s1 * ex;
    by = ay + s1 * ey;
    ax += s0 * ex;
    ay += s0 * ey;
    // an end near the top or bottom face: moved along the segment onto the face
    auto snap = [&](double& x, double& y, double face) {
      if (std::abs(y - face) > tol || y == face || std::abs(uy) < 1e-9) return;
      const double s = (face - y) / uy, nx = x + s * ux;
      if (std::abs(s) > 2.0 * tol + 1e-12 || nx < x0 || nx > x1) return;
      x = nx;
      y = face;
    };
    snap(ax, ay, y1);
    snap(ax, ay, y0);
    snap(bx, by, y1);
    snap(bx, by, y0);
    const double L = std::hypot(bx - ax, by - ay);
    if (!(L > 0.0)) continue;
    segs.push_back({ax, ay, (bx - ax) / L, (by - ay) / L, L, cubic_law_transmissivity(c.aperture),
                    static_cast<int32_t>(k)});
    const int32_t pa = new_point(ax, ay), pb = new_point(bx, by);
    nodes.push_back({{0.0, pa}, {L, pb}});
  }
}

// The junctions: ends that meet, ends on another segment's interior (T junctions) and
// proper crossings, between pairs of segments found through bins of at least the longest
// segment.
void Builder::join_segments() {
  const size_t n = segs.size();
  double lmax = 0.0;
  for (const Seg& s : segs) lmax = std::max(lmax, s.L);
  const double bin = std::max({lmax + 2.0 * tol, 1e-3 * (x1 - x0), 1e-3 * (y1 - y0), 1e-12});
  const int nbx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / bin)) + 1);
  const int nby = std::max(1, static_cast<int>(std::ceil((y1 - y0) / bin)) + 1);
  std::vector<std::vector<int32_t>> bins(static_cast<size_t>(nbx) * nby);
  auto bin_range = [&](const Seg& s, int& i0, int& i1, int& j0, int& j1) {
    const double bx = s.ax + s.L * s.ux, by = s.ay + s.L * s.uy;
    auto bi = [&](double x) {
      return std::clamp(static_cast<int>(std::floor((x - x0) / bin)), 0, nbx - 1);
    };
    auto bj = [&](double y) {
      return std::clamp(static_cast<int>(std::floor((y - y0) / bin)), 0, nby - 1);
    };
    i0 = bi(std::min(s.ax, bx) - tol);
    i1 = bi(std::max(s.ax, bx) + tol);
    j0 = bj(std::min(s.ay, by) - tol);
    j1 = bj(std::max(s.ay, by) + tol);
  };
  for (size_t k = 0; k < n; ++k) {
    int i0, i1, j0, j1;
    bin_range(segs[k], i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) bins[static_cast<size_t>(j) * nbx + i].push_back(k);
  }
  std::vector<int32_t> cand;
  for (size_t a = 0; a < n; ++a) {
    int i0, i1, j0, j1;
    bin_range(segs[a], i0, i1, j0, j1);
    cand.clear();
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        for (int32_t b : bins[static_cast<size_t>(j) * nbx + i])
          if (static_cast<size_t>(b) > a) cand.push_back(b);
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    const Seg& A = segs[a];
    for (int32_t b : cand) {
      const Seg& B = segs[b];
      const double end_x[2][2] = {{A.ax, A.ax + A.L * A.ux}, {B.ax, B.ax + B.L * B.ux}};
      const double end_y[2][2] = {{A.ay, A.ay + A.L * A.uy}, {B.ay, B.ay + B.L * B.uy}};
      const int32_t end_id[2][2] = {{nodes[a][0].pid, nodes[a][1].pid},
                                    {nodes[b][0].pid, nodes[b][1].pid}};
      for (int e = 0; e < 2; ++e)
        for (int f = 0; f < 2; ++f)
          if (std::hypot(end_x[0][e] - end_x[1][f], end_y[0][e] - end_y[1][f]) <= tol)
            uf.unite(end_id[0][e], end_id[1][f]);
      // an end of one within the tolerance of the other's interior: a T junction
      const Seg* S[2] = {&A, &B};
      const size_t idx[2] = {a, static_cast<size_t>(b)};
      for (int m = 0; m < 2; ++m) {
        const Seg& on = *S[1 - m];
        for (int e = 0; e < 2; ++e) {
          const double qx = end_x[m][e] - on.ax, qy = end_y[m][e] - on.ay;
          const double s = qx * on.ux + qy * on.uy;
          if (s <= tol || s >= on.L - tol) continue;
          if (std::abs(cross(on.ux, on.uy, qx, qy)) > tol) continue;
          nodes[idx[1 - m]].push_back({s, end_id[m][e]});
        }
      }
      // a proper crossing
      const double den = cross(A.ux, A.uy, B.ux, B.uy);
      if (std::abs(den) < 1e-12) continue;
      const double wx = B.ax - A.ax, wy = B.ay - A.ay;
      const double s = cross(wx, wy, B.ux, B.uy) / den, r = cross(wx, wy, A.ux, A.uy) / den;
      if (s <= tol || s >= A.L - tol || r <= tol || r >= B.L - tol) continue;
      const int32_t p = new_point(A.ax + s * A.ux, A.ay + s * A.uy);
      nodes[a].push_back({s, p});
      nodes[b].push_back({r, p});
    }
  }
}

// A node where a segment crosses a boundary between cells.
void Builder::add_cell_crossings(const CellGrid& grid) {
  const size_t n = segs.size();
  const double dx = grid.dx();
  for (size_t k = 0; k < n; ++k) {
    const Seg& s = segs[k];
    const double eps = 1e-12 * std::max(1.0, s.L);
    auto add = [&](double t) {
      if (t > eps && t < s.L - eps)
        nodes[k].push_back({t, new_point(s.ax + t * s.ux, s.ay + t * s.uy)});
    };
    if (std::abs(s.ux) > 1e-15)
      for (int m = 1; m < grid.nx; ++m) add((grid.x0 + m * dx - s.ax) / s.ux);
    if (std::abs(s.uy) > 1e-15)
      for (size_t m = 1; m + 1 < grid.row_y.size(); ++m) add((grid.row_y[m] - s.ay) / s.uy);
  }
}

// The pieces between consecutive nodes of each segment, by the ids of their points; two
// nodes closer than a thousandth of the join tolerance (or of a cell) are one point: no
// channel so short that its conductance would dwarf the rest of the system's.
std::vector<NetworkPiece> Builder::pieces(const CellGrid& grid) {
  const size_t n = segs.size();
  const double shortest =
      1e-3 * (tol > 0.0 ? tol : std::min(grid.dx(), grid.row_y.back() - grid.row_y.front()));
  std::vector<NetworkPiece> raw;
  for (size_t k = 0; k < n; ++k) {
    auto& nd = nodes[k];
    std::stable_sort(nd.begin(), nd.end(), [](const Node& p, const Node& q) { return p.s < q.s; });
    const Seg& s = segs[k];
    size_t prev = 0;
    for (size_t m = 1; m < nd.size(); ++m) {
      const double len = nd[m].s - nd[prev].s;
      if (len <= shortest) {  // the same place twice: one point
        uf.unite(nd[prev].pid, nd[m].pid);
        continue;
      }
      const double t = 0.5 * (nd[m].s + nd[prev].s);
      const int cell = grid.cell_of(s.ax + t * s.ux, s.ay + t * s.uy);
      if (cell >= 0) raw.push_back({nd[prev].pid, nd[m].pid, cell, s.index, len, s.T});
      prev = m;
    }
  }
  return raw;
}

// The network of the pieces whose two ends are not joined, its points (each joined set of
// ids one point) numbered in the order the pieces first name them.
CrackNetwork Builder::numbered(const std::vector<NetworkPiece>& raw) {
  CrackNetwork out;
  // a point is on a face where any of the ends joined in it is
  std::vector<PointFace> face(px.size(), PointFace::kInside);
  const double on_face = 1e-12 * std::max(1.0, y1 - y0);
  for (size_t p = 0; p < px.size(); ++p) {
    PointFace& f = face[uf.find(static_cast<int32_t>(p))];
    if (std::abs(py[p] - y1) <= on_face)
      f = PointFace::kTop;
    else if (std::abs(py[p] - y0) <= on_face && f == PointFace::kInside)
      f = PointFace::kBottom;
  }
  std::vector<int32_t> index(px.size(), -1);
  auto id = [&](int32_t p) {
    const int32_t r = uf.find(p);
    if (index[r] < 0) {
      index[r] = static_cast<int32_t>(out.points.size());
      out.points.push_back({px[r], py[r], face[r]});
    }
    return index[r];
  };
  for (NetworkPiece p : raw) {
    if (uf.find(p.a) == uf.find(p.b)) continue;  // (its two ends joined: no channel)
    p.a = id(p.a);
    p.b = id(p.b);
    out.pieces.push_back(p);
  }
  return out;
}

}  // namespace

CrackNetwork build_crack_network(const std::vector<CrackSegment>& segments, double x0, double y0,
                                 double x1, double y1, const CellGrid& grid, double join) {
  Builder b{x0, y0, x1, y1, std::max(0.0, join), {}, {}, {}, {}, {}};
  b.add_segments(segments);
  b.join_segments();
  b.add_cell_crossings(grid);
  const std::vector<NetworkPiece> raw = b.pieces(grid);
  return b.numbered(raw);
}

}  // namespace claydem::analysis
