// claydem::analysis barrier flow -- steady Darcy flow through a cracked clay barrier and the
// layer under it, with the open cracks as an embedded network of channels (docs/cap_cover.md,
// "Barrier tightness").
//
// The porous media: the barrier's box [x0, x1] x [y0, y1] as nx x ny cells of conductivity
// k_clay; under it, optionally, a layer of its own conductivity (its first row of cells, the
// interface, may have another) down to a drained base. Two-point fluxes between cell centres
// (half-cell resistances in series across rows). Head 1 m on the barrier's top face (water
// standing on it), 0 on the base (or on the barrier's bottom face where no layer lies under
// it), no flow across the sides.
//
// The cracks (analysis/crack_network.h): every piece of the network is a channel of
// transmissivity T (cubic law on its hydraulic aperture) between its two points, T / l, and
// exchanges water with the cell it lies in through 2 k l / <d> (both faces of the crack; <d>
// the mean distance from the cell to the piece), half of it at each of its points -- the
// embedded discrete fracture model of reservoir codes (Li & Lee 2008; MRST, GEOS). Points on
// the top face take its head; points on the barrier's bottom face discharge into the cell
// under them (or take head 0 where nothing lies under the barrier). The symmetric sparse
// system is solved with Eigen's SimplicialLDLT (direct, deterministic).
//
// Closed forms (tests/analysis/barrier_flow_test.cpp): no crack gives k_eq = k_clay; a straight
// crack across the layer at an angle theta to the faces adds T sin(theta) / W at any angle and any
// grid; channels in series and in parallel add as conductances; a crack parallel to the faces
// leaves k_eq as it is; a crack from the top face to a depth d keeps k_eq between k_clay and
// k_clay / (1 - d / H).
#pragma once
#include <vector>

#include "claydem/analysis/crack_network.h"
#include "claydem/analysis/hydraulic_aperture.h"

namespace claydem::analysis {

struct FlowGrid {
  double x0, y0, x1, y1;  // the barrier's box (y0 bottom face, y1 top face), m
  int nx, ny;             // cells across and through the barrier
};

// The layer under the barrier, down to the drained base.
struct BelowBarrier {
  double thickness_m = 0.0;   // 0: the barrier's bottom face is drained
  double conductivity = 0.0;  // m/s
  double interface_conductivity =
      0.0;     // its first row of cells under the barrier (0: as the layer)
  int ny = 0;  // rows of cells (0: as tall as the barrier's)
};

struct FlowOptions {
  BelowBarrier below;
  double join_tolerance_m = -1.0;           // crack ends this close join (< 0: a quarter of a cell)
  double window_x0 = 0.0, window_x1 = 0.0;  // the part of the leak counted apart (over the plate)
};

struct FlowResult {
  double k_eq = 0.0;          // equivalent vertical conductivity of the barrier, Q H / W, m/s
  double q_total = 0.0;       // the leak: what leaves the base for 1 m of head, m^3/s per m
  double q_window = 0.0;      // the part of it between window_x0 and window_x1
  double q_network_in = 0.0;  // what enters the crack network through the top face
  CellGrid cells;             // every row, bottom-up: the layer under the barrier, then the barrier
  int barrier_row0 = 0;       // the barrier's first row
  std::vector<double> k;      // per cell, m/s
  std::vector<double> head;   // per cell (row-major from the bottom-left), m
  CrackNetwork network;
  std::vector<double> point_head;  // m
  std::vector<double> piece_flow;  // from its point a to b, m^3/s per m
  // per input segment: the largest flow along any of its pieces (0: closed or outside)
  std::vector<double> segment_flow;
};

FlowResult solve_barrier_flow(const FlowGrid& grid, double k_clay,
                              const std::vector<CrackSegment>& cracks, const FlowOptions& options);
// The barrier alone, drained at its bottom face.
FlowResult solve_barrier_flow(const FlowGrid& grid, double k_clay,
                              const std::vector<CrackSegment>& cracks, double window_x0,
                              double window_x1);

}  // namespace claydem::analysis
