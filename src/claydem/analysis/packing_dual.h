// claydem::analysis packing dual -- the voids of a disc packing and the faces between them:
// the Delaunay triangulation of the disc centres (Qhull), each triangle a void, each edge
// (i, j) the face through which two neighbour discs i and j may part. A crack between i and
// j runs along the edge's dual: from the centroid of the triangle on one side to that of the
// triangle on the other, so that the cracks of two faces of one void meet at its centroid
// and the crack network follows the packing (docs/cap_cover.md, "Barrier tightness").
//
// Triangles with an edge longer than max_edge_ratio (r_i + r_j) are not voids of the packing
// (slivers of the hull, holes) and are left out; an edge of one triangle only is a boundary
// edge. The same input gives the same triangles in the same order.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace claydem::analysis {

struct PackingDual {
  struct Edge {
    int32_t a, b;    // the two discs (input indices, a < b)
    int32_t t0, t1;  // the triangles on its two sides (t1 = -1: a boundary edge)
  };
  std::vector<std::array<int32_t, 3>> triangles;
  std::vector<double> cx, cy;  // each triangle's centroid
  std::vector<Edge> edges;     // sorted by (a, b)
  // the edge of discs a and b, -1 none
  int32_t find(int32_t a, int32_t b) const;
};

PackingDual packing_dual(const std::vector<double>& x, const std::vector<double>& y,
                         const std::vector<double>& r, double max_edge_ratio = 1.5);

}  // namespace claydem::analysis
