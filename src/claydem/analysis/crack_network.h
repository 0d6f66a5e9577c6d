// claydem::analysis crack network -- open crack segments as a connected network of channels
// embedded in a grid of cells (docs/cap_cover.md, "Barrier tightness").
//
// Each segment (centre, unit direction, length, hydraulic aperture) is clipped to the
// barrier's box. Segments join where they meet: two ends closer than the join tolerance
// share a point; an end within the tolerance of another segment's interior joins it there
// (a T junction); two segments that cross share the crossing point. An end within the
// tolerance of the barrier's top or bottom face is moved along its segment onto the face.
// The segments are then cut at every junction and at every cell boundary they cross, so
// that each piece lies in one cell: the network's edges are the pieces, its nodes the
// points between them. Every loop runs in the segments' order: the same input gives the
// same network, bit for bit.
#pragma once
#include <cstdint>
#include <vector>

namespace claydem::analysis {

struct CrackSegment {
  double x, y;      // centre, m
  double tx, ty;    // unit direction along the crack
  double length;    // m
  double aperture;  // hydraulic aperture, m (0: closed, not part of the network)
};

// The grid's columns (uniform over [x0, x1]) and rows (row_y: ny + 1 increasing edges).
struct CellGrid {
  double x0 = 0.0, x1 = 0.0;
  int nx = 0;
  std::vector<double> row_y;
  int rows() const { return static_cast<int>(row_y.size()) - 1; }
  double dx() const { return (x1 - x0) / nx; }
  // the cell holding (x, y), -1 outside
  int cell_of(double x, double y) const;
};

enum class PointFace : uint8_t { kInside, kTop, kBottom };

struct NetworkPoint {
  double x, y;
  PointFace face;
};

struct NetworkPiece {
  int32_t a, b;     // its two points
  int32_t cell;     // the cell it lies in
  int32_t segment;  // the input segment it comes from
  double length;    // m
  double T;         // transmissivity, m^2/s (cubic law of the segment's aperture)
};

struct CrackNetwork {
  std::vector<NetworkPoint> points;
  std::vector<NetworkPiece> pieces;
};

// The network of the open segments inside the box [x0, x1] x [y0, y1] (y1 the top face, y0
// the bottom face), cut at the cells of `grid`; join: the join tolerance, m.
CrackNetwork build_crack_network(const std::vector<CrackSegment>& segments, double x0, double y0,
                                 double x1, double y1, const CellGrid& grid, double join);

}  // namespace claydem::analysis
