// claydem::analysis cracks -- bond failures grouped into cracks (the cap-cover analysis,
// docs/cap_cover.md "Cracks").
//
// A crack is a set of failures linked pairwise closer than `link` (m), with at least
// `min_bonds` members; failures are taken in time order at their reference positions
// (material coordinates). The first crack is the earliest failure of the first set to reach
// min_bonds members, confirmed at the displacement of the failure that made it that large.
// A crack crosses the layer [bottom, top] when it comes within one mean diameter `dmean` of
// both faces; its depth ratio is its vertical extent plus dmean over the thickness, at most 1.
#pragma once
#include <cstdint>
#include <vector>

namespace claydem::analysis {

struct Failure {
  double x, y;  // reference position, m
  double disp;  // the loading displacement at the failure, m
  bool tensile;
};

struct Cracks {
  std::vector<int> crack_of;    // per failure: its crack (an id), -1 when it belongs to none
  int first = -1;               // the first crack's earliest failure, -1: no crack
  double first_confirmed = -1;  // displacement at which the first crack reached min_bonds
  double through = -1;          // displacement at which a crack first crossed the layer
  int count = 0;                // cracks at the end
  double depth_ratio = 0.0;     // the deepest crack's vertical extent / thickness
};

Cracks find_cracks(const std::vector<Failure>& f, double link, int64_t min_bonds, double bottom,
                   double top, double dmean);

}  // namespace claydem::analysis
