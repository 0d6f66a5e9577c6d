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

}  // namespace

FlowResult solve_barrier_flow(const FlowGrid& g, double k_clay,
                              const std::vector<CrackSegment>& cracks, const FlowOptions& o) {
  const BelowBarrier& below = o.below;
  const bool has_below = below.thickness_m > 0.0;
  if (g.nx < 1 || g.ny < 1 || !(g.x1 > g.x0) || !(g.y1 > g.y0) || !(k_clay > 0.0) ||
      (has_below && !(below.conductivity > 0.0)))
    throw std::invalid_argument("solve_barrier_flow: an empty grid or a conductivity <= 0");
  FlowResult r;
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
  const int nx = g.nx, rows = c.rows(), n = nx * rows;
  const double dx = c.dx();
  auto dy = [&](int j) { return c.row_y[j + 1] - c.row_y[j]; };
  r.k.assign(n, k_clay);
  for (int j = 0; j < nb; ++j) {
    const double kj = j == nb - 1 && below.interface_conductivity > 0.0
                          ? below.interface_conductivity
                          : below.conductivity;
    std::fill(r.k.begin() + j * nx, r.k.begin() + (j + 1) * nx, kj);
  }
  const double join = o.join_tolerance_m >= 0.0 ? o.join_tolerance_m : 0.25 * std::min(dx, dy_b);
  r.network = build_crack_network(cracks, g.x0, g.y0, g.x1, g.y1, c, join);
  const auto& pts = r.network.points;
  const auto& pcs = r.network.pieces;
  const int np = static_cast<int>(pts.size());
  // unknowns: the cells, then the network's points that do not take a face's head
  std::vector<int> unknown(np, -1);
  std::vector<double> fixed(np, 0.0);
  int nu = n;
  for (int p = 0; p < np; ++p) {
    if (pts[p].face == PointFace::kTop)
      fixed[p] = 1.0;
    else if (pts[p].face == PointFace::kBottom && !has_below)
      fixed[p] = 0.0;
    else
      unknown[p] = nu++;
  }
  std::vector<Eigen::Triplet<double>> a;
  a.reserve(static_cast<size_t>(5 * n + 8 * pcs.size()));
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nu), diag = Eigen::VectorXd::Zero(nu);
  struct Boundary {
    int u;        // the unknown that drains or takes in
    double G, x;  // conductance, where
    bool top;     // to head 1 (else to the base, head 0)
    bool network;
  };
  std::vector<Boundary> bnd;
  auto link = [&](int u, int v, double G) {  // two unknowns
    a.emplace_back(u, v, -G);
    a.emplace_back(v, u, -G);
    diag[u] += G;
    diag[v] += G;
  };
  auto to_point = [&](int u, int p, double G, double x) {  // an unknown and a point
    if (unknown[p] >= 0) return link(u, unknown[p], G);
    diag[u] += G;
    rhs[u] += G * fixed[p];
    bnd.push_back({u, G, x, fixed[p] > 0.5, true});
  };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < nx; ++i) {
      const int cc = j * nx + i;
      if (i + 1 < nx) {
        const double k1 = r.k[cc], k2 = r.k[cc + 1];
        link(cc, cc + 1, 2.0 * k1 * k2 / (k1 + k2) * dy(j) / dx);
      }
      if (j + 1 < rows)
        link(cc, cc + nx, dx / (0.5 * dy(j) / r.k[cc] + 0.5 * dy(j + 1) / r.k[cc + nx]));
    }
  const double xc0 = g.x0 + 0.5 * dx;
  for (int i = 0; i < nx; ++i) {
    const int top = (rows - 1) * nx + i;
    const double gt = r.k[top] * dx / (0.5 * dy(rows - 1)), gb = r.k[i] * dx / (0.5 * dy(0));
    diag[top] += gt;
    rhs[top] += gt;
    bnd.push_back({top, gt, xc0 + i * dx, true, false});
    diag[i] += gb;
    bnd.push_back({i, gb, xc0 + i * dx, false, false});
  }
  for (const NetworkPiece& pc : pcs) {
    const NetworkPoint &A = pts[pc.a], &B = pts[pc.b];
    const double G = pc.T / pc.length;
    if (unknown[pc.a] >= 0 && unknown[pc.b] >= 0)
      link(unknown[pc.a], unknown[pc.b], G);
    else if (unknown[pc.a] >= 0)
      to_point(unknown[pc.a], pc.b, G, B.x);
    else if (unknown[pc.b] >= 0)
      to_point(unknown[pc.b], pc.a, G, A.x);
    // exchange with the cell, but not along a face that takes a head (the piece is at it)
    if (unknown[pc.a] < 0 && unknown[pc.b] < 0) continue;
    const int i = pc.cell % nx, j = pc.cell / nx;
    const double d = mean_distance(g.x0 + i * dx, c.row_y[j], dx, dy(j), A.x, A.y, B.x, B.y);
    const double G_fm = 2.0 * r.k[pc.cell] * pc.length / d;
    to_point(pc.cell, pc.a, 0.5 * G_fm, A.x);
    to_point(pc.cell, pc.b, 0.5 * G_fm, B.x);
  }
  // a crack's mouth on the barrier's bottom face discharges into the cell under it
  if (has_below)
    for (int p = 0; p < np; ++p) {
      if (pts[p].face != PointFace::kBottom) continue;
      const int cell = c.cell_of(pts[p].x, g.y0 - 0.5 * dy(nb - 1));
      if (cell >= 0) link(cell, unknown[p], r.k[cell] * dx / (0.5 * dy(nb - 1)));
    }
  for (int u = 0; u < nu; ++u) a.emplace_back(u, u, diag[u]);
  Eigen::SparseMatrix<double> A(nu, nu);
  A.setFromTriplets(a.begin(), a.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error(
        "solve_barrier_flow: the flow system could not be factorised (channels far too "
        "conductive beside the media: hydraulic apertures of millimetres and more, where the "
        "cubic law no longer holds)");
  const Eigen::VectorXd h = solver.solve(rhs);
  r.head.assign(h.data(), h.data() + n);
  r.point_head.resize(np);
  for (int p = 0; p < np; ++p) r.point_head[p] = unknown[p] >= 0 ? h[unknown[p]] : fixed[p];
  r.piece_flow.resize(pcs.size());
  r.segment_flow.assign(cracks.size(), 0.0);
  for (size_t k = 0; k < pcs.size(); ++k) {
    const NetworkPiece& pc = pcs[k];
    r.piece_flow[k] = pc.T / pc.length * (r.point_head[pc.a] - r.point_head[pc.b]);
    double& s = r.segment_flow[pc.segment];
    s = std::max(s, std::abs(r.piece_flow[k]));
  }
  for (const Boundary& b : bnd) {
    if (b.top) {
      if (b.network) r.q_network_in += b.G * (1.0 - h[b.u]);
      continue;
    }
    const double q = b.G * h[b.u];
    r.q_total += q;
    if (b.x >= o.window_x0 && b.x <= o.window_x1) r.q_window += q;
  }
  r.k_eq = r.q_total * (g.y1 - g.y0) / (g.x1 - g.x0);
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
