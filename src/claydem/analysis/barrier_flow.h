// claydem::analysis barrier flow -- the hydraulic conductivity of a cracked clay layer
// (docs/cap_cover.md, "Barrier tightness").
//
// The layer, in its reference (material) coordinates, is a grid of nx x ny cells. Intact clay
// is a porous medium of conductivity k_clay (m/s). Each open crack segment (a broken bond: its
// reference centre, its direction along the crack, its length and its aperture a) is a
// parallel-plate channel of transmissivity T = rho_w g a^3 / (12 mu_w) (cubic law, m^2/s),
// smeared over the cells it crosses as a crack tensor: a cell of area A gains
// T l t (x) t / A of conductivity (l: the segment's length inside the cell, t its unit
// direction; the off-diagonal term is left out of the five-point stencil). Darcy flow
// between cell centres through faces of harmonic-mean conductivity, head 1 m along the top
// face and 0 along the bottom, no flow across the sides; the sparse symmetric system is
// solved with Eigen's SimplicialLDLT (direct, deterministic).
//
// From the solution: the flow through the bottom face Q (m^3/s per m of profile for 1 m of
// head), the equivalent vertical conductivity k_eq = Q H / W (H, W the layer's thickness
// and width), and the flow through a window of the bottom face (over the plate).
// Closed forms: no crack gives k_eq = k_clay; a straight crack across the layer gives
// k_eq = k_clay + T / W; a crack parallel to the faces leaves k_eq as it is; a crack from
// the top that stops at depth f H cannot raise k_eq above k_clay / (1 - f).
#pragma once
#include <vector>

namespace claydem::analysis {

// Water at 20 degC and standard gravity.
inline constexpr double kWaterDensity_kg_per_m3 = 998.2;
inline constexpr double kWaterViscosity_Pa_s = 1.002e-3;
inline constexpr double kGravity_m_per_s2 = 9.81;

// Transmissivity of a parallel-plate channel of aperture a (m): rho_w g a^3 / (12 mu_w), m^2/s.
double cubic_law_transmissivity(double aperture_m);

struct CrackSegment {
  double x, y;      // reference centre, m
  double tx, ty;    // unit direction along the crack
  double length;    // m
  double aperture;  // opening between the two surfaces, m (0: closed)
};

struct FlowGrid {
  double x0, y0, x1, y1;  // the layer's reference box (y0 bottom face, y1 top face), m
  int nx, ny;             // cells across and through the layer
};

struct FlowResult {
  double k_eq = 0.0;             // equivalent vertical conductivity, m/s
  double q_total = 0.0;          // flow through the bottom face for 1 m of head, m^3/s per m
  double q_window = 0.0;         // the part of it between window_x0 and window_x1
  std::vector<double> head;      // per cell (row-major from the bottom-left), m
  std::vector<double> kxx, kyy;  // the cells' conductivities (clay + cracks), m/s
  // the flow through each cell across and along the layer: the mean of the magnitudes of
  // the fluxes through its two horizontal (qy) and its two vertical faces (qx), m^3/s per m
  std::vector<double> qx, qy;
};

FlowResult solve_barrier_flow(const FlowGrid& grid, double k_clay,
                              const std::vector<CrackSegment>& cracks, double window_x0,
                              double window_x1);

}  // namespace claydem::analysis
