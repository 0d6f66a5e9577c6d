// claydem::analysis seal ligament -- what holds a cracked barrier's seal, and how far it is
// from failing (docs/cap_cover.md, "Barrier tightness").
//
// The connected parts of the open crack network (analysis/crack_network.h; its pieces that
// carry at least a cell's width of clay, T >= k_clay min(dx, dy)), the top face and
// the bottom face are the nodes of a graph; two nodes are joined by the shortest stretch of
// intact clay between them (between two parts: their closest points; between a part and a
// face: its point nearest the face, straight across; between the faces: the thickness). The
// ligament is the shortest path from the top face to the bottom face: the least intact clay the
// water has to cross, through cracks that carry it a thousandfold faster. 0: a crack network
// crosses the barrier. Its stretches say where it lies. The figure "without it": the flow solved
// again with every stretch of the ligament cracked as a channel of the largest hydraulic aperture
// of the network.
#pragma once
#include <vector>

#include "claydem/analysis/barrier_flow.h"

namespace claydem::analysis {

struct LigamentStretch {
  double x0, y0, x1, y1;  // from (the upper end) to (the lower end), m
  double length() const;
};

struct SealLigament {
  double length_m = 0.0;                   // the intact clay along the path, m
  std::vector<LigamentStretch> stretches;  // top-down; empty where no crack is open
  bool cracked_through = false;            // a crack network crosses the barrier
  double aperture_m = 0.0;                 // the largest hydraulic aperture of the network
  double k_eq_without = -1.0;              // k_eq with the ligament cracked (-1: no network)
};

// From a solved flow (`flow`, of `cracks` on `grid` with `options`): the ligament, and
// unless `without` is false the flow solved again without it. Stretches between two parts of
// the network are looked for up to search_m apart (<= 0: any distance): a ligament shorter
// than search_m is exact (none of its stretches can be longer), a longer one is an upper
// bound of at least search_m.
SealLigament seal_ligament(const FlowResult& flow, const FlowGrid& grid, double k_clay,
                           const std::vector<CrackSegment>& cracks, const FlowOptions& options,
                           bool without = true, double search_m = 0.0);

}  // namespace claydem::analysis
