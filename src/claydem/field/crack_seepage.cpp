#include "claydem/field/crack_seepage.h"

#include <algorithm>
#include <cmath>

namespace claydem::field {

double pore_head_at(const analysis::FlowResult& flow, double x, double y) {
  const analysis::CellGrid& g = flow.cells;
  const int rows = g.rows();
  if (g.nx < 1 || rows < 1) return 0.0;
  const int col = std::clamp(static_cast<int>(std::floor((x - g.x0) / g.dx())), 0, g.nx - 1);
  // the column's profile: 0 on the base, each cell's head at its centre, 1 on the top face
  double y_lo = g.row_y.front(), h_lo = 0.0;
  if (y <= y_lo) return 0.0;
  for (int j = 0; j <= rows; ++j) {
    const double y_hi = j < rows ? 0.5 * (g.row_y[j] + g.row_y[j + 1]) : g.row_y.back();
    const double h_hi = j < rows ? flow.head[static_cast<size_t>(j) * g.nx + col] : 1.0;
    if (y <= y_hi) return y_hi > y_lo ? h_lo + (h_hi - h_lo) * (y - y_lo) / (y_hi - y_lo) : h_hi;
    y_lo = y_hi;
    h_lo = h_hi;
  }
  return 1.0;
}

std::vector<FaceSeepage> face_seepage(const BarrierTightness& tightness,
                                      const BarrierTightness::Reading& reading) {
  const size_t n = reading.segments.size();
  std::vector<double> sum(n, 0.0), len(n, 0.0);
  const analysis::CrackNetwork& net = reading.flow.network;
  for (const analysis::NetworkPiece& pc : net.pieces) {
    if (pc.segment < 0 || static_cast<size_t>(pc.segment) >= n) continue;  // the interface's
    const double h = 0.5 * (reading.flow.point_head[pc.a] + reading.flow.point_head[pc.b]);
    sum[pc.segment] += h * pc.length;
    len[pc.segment] += pc.length;
  }
  const double base = tightness.drained_base_y();
  std::vector<FaceSeepage> out(n);
  for (size_t k = 0; k < n; ++k) {
    const analysis::CrackSegment& s = reading.segments[k];
    FaceSeepage& f = out[k];
    f.id_i = reading.ids[k].first;
    f.id_j = reading.ids[k].second;
    f.phi = len[k] > 0.0 ? sum[k] / len[k] : pore_head_at(reading.flow, s.x, s.y);
    f.height = s.y - base;
  }
  return out;
}

}  // namespace claydem::field
