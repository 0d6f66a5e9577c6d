#include "claydem/analysis/barrier_flow.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace claydem::analysis {

namespace {

// The mean distance from a cell to a piece (a, b), from 8 x 8 points of the cell.
double mean_distance(double cx0, double cy0, double w, double h, double ax, double ay, double bx,
                     double by) {
  const double ex = bx - ax, ey = by - ay, l2 = ex * ex + ey * ey;
  double sum = 0.0;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      const double x = cx0 + (i + 0.5) * w / 8.0, y = cy0 + (j + 0.5) * h / 8.0;
      const double t = l2 > 0.0 ? std::clamp(((x - ax) * ex + (y - ay) * ey) / l2, 0.0, 1.0) : 0.0;
      sum += std::hypot(x - ax - t * ex, y - ay - t * ey);
    }
  return sum / 64.0;
}

// The height of row j of the cells.
double row_height(const CellGrid& c, int j) {
  return c.row_y[j + 1] - c.row_y[j];
}

// The rows of cells (the layer under the barrier, then the barrier) and their
// conductivities into r.cells, r.barrier_row0 and r.k.
void set_up_cells(const FlowGrid& g, double k_clay, const BelowBarrier& below, FlowResult& r) {
  const bool has_below = below.thickness_m > 0.0;
  const double dy_b = (g.y1 - g.y0) / g.ny;
  const int nb = !has_below ? 0
                 : below.ny > 0
                     ? below.ny
                     : std::max(1, static_cast<int>(std::lround(below.thickness_m / dy_b)));
  CellGrid& c = r.cells;
  c.x0 = g.x0;
  c.x1 = g.x1;
  c.nx = g.nx;
  for (int j = 0; j < nb; ++j) c.row_y.push_back(g.y0 - below.thickness_m * (nb - j) / nb);
  for (int j = 0; j <= g.ny; ++j) c.row_y.push_back(g.y0 + (g.y1 - g.y0) * j / g.ny);
  r.barrier_row0 = nb;
  const int nx = g.nx, n = nx * c.rows();
  r.k.assign(n, k_clay);
  for (int j = 0; j < nb; ++j) {
    const double kj = j == nb - 1 && below.interface_conductivity > 0.0
                          ? below.interface_conductivity
                          : below.conductivity;
    std::fill(r.k.begin() + j * nx, r.k.begin() + (j + 1) * nx, kj);
  }
}

// A conductance where water leaves or enters the model.
struct Boundary {
  int u;        // the unknown that drains or takes in
  double G, x;  // conductance, where
  bool top;     // to head 1 (else to the base, head 0)
  bool network;
};

// The linear system of the heads: the cells' unknowns, then those of the network's points
// that do not take a face's head; its matrix as triplets and diagonal, its right-hand side,
// and the boundary conductances.
struct FlowSystem {
  std::vector<int> unknown;   // per network point: its unknown (-1: a fixed head)
  std::vector<double> fixed;  // per network point: its fixed head
  int nu = 0;
  std::vector<Eigen::Triplet<double>> a;
  Eigen::VectorXd rhs, diag;
  std::vector<Boundary> bnd;

  // A conductance between two unknowns.
  void link(int u, int v, double G) {
    a.emplace_back(u, v, -G);
    a.emplace_back(v, u, -G);
    diag[u] += G;
    diag[v] += G;
  }
  // A conductance between an unknown and a network point.
  void to_point(int u, int p, double G, double x) {
    if (unknown[p] >= 0) return link(u, unknown[p], G);
    diag[u] += G;
    rhs[u] += G * fixed[p];
    bnd.push_back({u, G, x, fixed[p] > 0.5, true});
  }
};

// The system's unknowns: the n cells, then the network's points that do not take a face's
// head (the top face's 1, the drained bottom face's 0).
FlowSystem number_unknowns(const std::vector<NetworkPoint>& pts, size_t pieces, int n,
                           bool has_below) {
  const int np = static_cast<int>(pts.size());
  FlowSystem s;
  s.unknown.assign(np, -1);
  s.fixed.assign(np, 0.0);
  int nu = n;
  for (int p = 0; p < np; ++p) {
    if (pts[p].face == PointFace::kTop)
      s.fixed[p] = 1.0;
    else if (pts[p].face == PointFace::kBottom && !has_below)
      s.fixed[p] = 0.0;
    else
      s.unknown[p] = nu++;
  }
  s.nu = nu;
  s.a.reserve(static_cast<size_t>(5 * n + 8 * pieces));
  s.rhs = Eigen::VectorXd::Zero(nu);
  s.diag = Eigen::VectorXd::Zero(nu);
  return s;
}

// The conductances between neighbouring cells, and those of the top and bottom rows to
// the faces' heads.
void add_media(FlowSystem& s, const FlowGrid& g, const FlowResult& r) {
  const CellGrid& c = r.cells;
  const int nx = g.nx, rows = c.rows();
  const double dx = c.dx();
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < nx; ++i) {
      const int cc = j * nx + i;
      if (i + 1 < nx) {
        const double k1 = r.k[cc], k2 = r.k[cc + 1];
        s.link(cc, cc + 1, 2.0 * k1 * k2 / (k1 + k2) * row_height(c, j) / dx);
      }
      if (j + 1 < rows)
        s.link(cc, cc + nx,
               dx / (0.5 * row_height(c, j) / r.k[cc] + 0.5 * row_height(c, j + 1) / r.k[cc + nx]));
    }
  const double xc0 = g.x0 + 0.5 * dx;
  for (int i = 0; i < nx; ++i) {
    const int top = (rows - 1) * nx + i;
    const double gt = r.k[top] * dx / (0.5 * row_height(c, rows - 1)),
                 gb = r.k[i] * dx / (0.5 * row_height(c, 0));
    s.diag[top] += gt;
    s.rhs[top] += gt;
    s.bnd.push_back({top, gt, xc0 + i * dx, true, false});
    s.diag[i] += gb;
    s.bnd.push_back({i, gb, xc0 + i * dx, false, false});
  }
}

// The conductances of the network's pieces, their exchange with the cells they lie in, and
// the crack mouths on the barrier's bottom face into the cells under it.
void add_network(FlowSystem& s, const FlowGrid& g, const FlowResult& r, bool has_below) {
  const CellGrid& c = r.cells;
  const auto& pts = r.network.points;
  const auto& pcs = r.network.pieces;
  const int np = static_cast<int>(pts.size()), nx = g.nx, nb = r.barrier_row0;
  const double dx = c.dx();
  const std::vector<int>& unknown = s.unknown;
  for (const NetworkPiece& pc : pcs) {
    const NetworkPoint &A = pts[pc.a], &B = pts[pc.b];
    const double G = pc.T / pc.length;
    if (unknown[pc.a] >= 0 && unknown[pc.b] >= 0)
      s.link(unknown[pc.a], unknown[pc.b], G);
    else if (unknown[pc.a] >= 0)
      s.to_point(unknown[pc.a], pc.b, G, B.x);
    else if (unknown[pc.b] >= 0)
      s.to_point(unknown[pc.b], pc.a, G, A.x);
    // exchange with the cell, but not along a face that takes a head (the piece is at it)
    if (unknown[pc.a] < 0 && unknown[pc.b] < 0) continue;
    const int i = pc.cell % nx, j = pc.cell / nx;
    const double d =
        mean_distance(g.x0 + i * dx, c.row_y[j], dx, row_height(c, j), A.x, A.y, B.x, B.y);
    const double G_fm = 2.0 * r.k[pc.cell] * pc.length / d;
    s.to_point(pc.cell, pc.a, 0.5 * G_fm, A.x);
    s.to_point(pc.cell, pc.b, 0.5 * G_fm, B.x);
  }
  // a crack's mouth on the barrier's bottom face discharges into the cell under it
  if (has_below)
    for (int p = 0; p < np; ++p) {
      if (pts[p].face != PointFace::kBottom) continue;
      const int cell = c.cell_of(pts[p].x, g.y0 - 0.5 * row_height(c, nb - 1));
      if (cell >= 0) s.link(cell, unknown[p], r.k[cell] * dx / (0.5 * row_height(c, nb - 1)));
    }
}

// The heads of every unknown (sparse LDLT); throws where the system cannot be factorised.
Eigen::VectorXd solve_heads(FlowSystem& s) {
  for (int u = 0; u < s.nu; ++u) s.a.emplace_back(u, u, s.diag[u]);
  Eigen::SparseMatrix<double> A(s.nu, s.nu);
  A.setFromTriplets(s.a.begin(), s.a.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error(
        "solve_barrier_flow: the flow system could not be factorised (channels far too "
        "conductive beside the media: hydraulic apertures of millimetres and more, where the "
        "cubic law no longer holds)");
  return solver.solve(s.rhs);
}

// The heads, the flows along the pieces and segments, and the flows through the faces
// into r.
void collect_flows(const FlowSystem& s, const Eigen::VectorXd& h, const FlowGrid& g,
                   const std::vector<CrackSegment>& cracks, const FlowOptions& o, int n,
                   FlowResult& r) {
  const auto& pcs = r.network.pieces;
  const int np = static_cast<int>(r.network.points.size());
  r.head.assign(h.data(), h.data() + n);
  r.point_head.resize(np);
  for (int p = 0; p < np; ++p) r.point_head[p] = s.unknown[p] >= 0 ? h[s.unknown[p]] : s.fixed[p];
  r.piece_flow.resize(pcs.size());
  r.segment_flow.assign(cracks.size(), 0.0);
  for (size_t k = 0; k < pcs.size(); ++k) {
    const NetworkPiece& pc = pcs[k];
    r.piece_flow[k] = pc.T / pc.length * (r.point_head[pc.a] - r.point_head[pc.b]);
    double& sf = r.segment_flow[pc.segment];
    sf = std::max(sf, std::abs(r.piece_flow[k]));
  }
  for (const Boundary& b : s.bnd) {
    if (b.top) {
      if (b.network) r.q_network_in += b.G * (1.0 - h[b.u]);
      continue;
    }
    const double q = b.G * h[b.u];
    r.q_total += q;
    if (b.x >= o.window_x0 && b.x <= o.window_x1) r.q_window += q;
  }
  r.k_eq = r.q_total * (g.y1 - g.y0) / (g.x1 - g.x0);
}

}  // namespace

FlowResult solve_barrier_flow(const FlowGrid& g, double k_clay,
                              const std::vector<CrackSegment>& cracks, const FlowOptions& o) {
  const BelowBarrier& below = o.below;
  const bool has_below = below.thickness_m > 0.0;
  if (g.nx < 1 || g.ny < 1 || !(g.x1 > g.x0) || !(g.y1 > g.y0) || !(k_clay > 0.0) ||
      (has_below && !(below.conductivity > 0.0)))
    throw std::invalid_argument("solve_barrier_flow: an empty grid or a conductivity <= 0");
  FlowResult r;
  set_up_cells(g, k_clay, below, r);
  const CellGrid& c = r.cells;
  const int n = g.nx * c.rows();
  const double dx = c.dx(), dy_b = (g.y1 - g.y0) / g.ny;
  const double join = o.join_tolerance_m >= 0.0 ? o.join_tolerance_m : 0.25 * std::min(dx, dy_b);
  r.network = build_crack_network(cracks, g.x0, g.y0, g.x1, g.y1, c, join);
  FlowSystem s = number_unknowns(r.network.points, r.network.pieces.size(), n, has_below);
  add_media(s, g, r);
  add_network(s, g, r, has_below);
  const Eigen::VectorXd h = solve_heads(s);
  collect_flows(s, h, g, cracks, o, n, r);
  return r;
}

FlowResult solve_barrier_flow(const FlowGrid& grid, double k_clay,
                              const std::vector<CrackSegment>& cracks, double window_x0,
                              double window_x1) {
  FlowOptions o;
  o.window_x0 = window_x0;
  o.window_x1 = window_x1;
  return solve_barrier_flow(grid, k_clay, cracks, o);
}

}  // namespace claydem::analysis
