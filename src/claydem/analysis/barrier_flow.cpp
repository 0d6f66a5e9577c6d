#include "claydem/analysis/barrier_flow.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace claydem::analysis {

double cubic_law_transmissivity(double a) {
  return kWaterDensity_kg_per_m3 * kGravity_m_per_s2 * a * a * a / (12.0 * kWaterViscosity_Pa_s);
}

namespace {
double harmonic(double a, double b) {
  return a + b > 0.0 ? 2.0 * a * b / (a + b) : 0.0;
}
}  // namespace

FlowResult solve_barrier_flow(const FlowGrid& g, double k_clay,
                              const std::vector<CrackSegment>& cracks, double window_x0,
                              double window_x1) {
  if (g.nx < 1 || g.ny < 1 || !(g.x1 > g.x0) || !(g.y1 > g.y0) || !(k_clay > 0.0))
    throw std::invalid_argument("solve_barrier_flow: an empty grid or a conductivity <= 0");
  const int nx = g.nx, ny = g.ny, n = nx * ny;
  const double dx = (g.x1 - g.x0) / nx, dy = (g.y1 - g.y0) / ny;
  std::vector<double> kxx(n, k_clay), kyy(n, k_clay);
  // the crack tensors, from pieces of each segment much shorter than a cell
  const double piece_max = 0.125 * std::min(dx, dy);
  for (const CrackSegment& s : cracks) {
    if (!(s.aperture > 0.0) || !(s.length > 0.0)) continue;
    const double T = cubic_law_transmissivity(s.aperture);
    const int pieces = std::max(1, static_cast<int>(std::ceil(s.length / piece_max)));
    const double l = s.length / pieces;
    for (int k = 0; k < pieces; ++k) {
      const double u = (k + 0.5) / pieces - 0.5;
      const double px = s.x + u * s.length * s.tx, py = s.y + u * s.length * s.ty;
      const int i = static_cast<int>(std::floor((px - g.x0) / dx));
      const int j = static_cast<int>(std::floor((py - g.y0) / dy));
      if (i < 0 || i >= nx || j < 0 || j >= ny) continue;
      const double w = T * l / (dx * dy);
      kxx[j * nx + i] += w * s.tx * s.tx;
      kyy[j * nx + i] += w * s.ty * s.ty;
    }
  }
  std::vector<Eigen::Triplet<double>> a;
  a.reserve(static_cast<size_t>(5 * n));
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n), diag = Eigen::VectorXd::Zero(n);
  auto link = [&](int p, int q, double G) {
    a.emplace_back(p, q, -G);
    a.emplace_back(q, p, -G);
    diag[p] += G;
    diag[q] += G;
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int c = j * nx + i;
      if (i + 1 < nx) link(c, c + 1, harmonic(kxx[c], kxx[c + 1]) * dy / dx);
      if (j + 1 < ny) link(c, c + nx, harmonic(kyy[c], kyy[c + nx]) * dx / dy);
    }
  std::vector<double> g_bottom(nx);
  for (int i = 0; i < nx; ++i) {
    const int top = (ny - 1) * nx + i;
    const double gt = kyy[top] * dx / (0.5 * dy);  // to the head 1 m on the top face
    diag[top] += gt;
    rhs[top] += gt;
    g_bottom[i] = kyy[i] * dx / (0.5 * dy);  // to the head 0 on the bottom face
    diag[i] += g_bottom[i];
  }
  for (int c = 0; c < n; ++c) a.emplace_back(c, c, diag[c]);
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(a.begin(), a.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("solve_barrier_flow: the flow system could not be factorised");
  const Eigen::VectorXd h = solver.solve(rhs);
  FlowResult r;
  r.head.assign(h.data(), h.data() + n);
  r.qx.assign(n, 0.0);
  r.qy.assign(n, 0.0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int c = j * nx + i;
      if (i + 1 < nx) {  // the face between c and c + 1
        const double q = std::abs(harmonic(kxx[c], kxx[c + 1]) * dy / dx * (h[c + 1] - h[c]));
        r.qx[c] += 0.5 * q;
        r.qx[c + 1] += 0.5 * q;
      }
      const double below =
          j > 0 ? harmonic(kyy[c], kyy[c - nx]) * dx / dy * (h[c] - h[c - nx]) : g_bottom[i] * h[c];
      const double above = j + 1 < ny ? harmonic(kyy[c], kyy[c + nx]) * dx / dy * (h[c + nx] - h[c])
                                      : kyy[c] * dx / (0.5 * dy) * (1.0 - h[c]);
      r.qy[c] = 0.5 * (std::abs(below) + std::abs(above));
    }
  r.kxx = kxx;
  r.kyy = kyy;
  for (int i = 0; i < nx; ++i) {
    const double q = g_bottom[i] * h[i];
    r.q_total += q;
    const double xc = g.x0 + (i + 0.5) * dx;
    if (xc >= window_x0 && xc <= window_x1) r.q_window += q;
  }
  r.k_eq = r.q_total * (g.y1 - g.y0) / (g.x1 - g.x0);
  return r;
}

}  // namespace claydem::analysis
