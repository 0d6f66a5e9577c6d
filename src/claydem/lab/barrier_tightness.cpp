#include "claydem/lab/barrier_tightness.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "claydem/lab/base_movement.h"

namespace claydem::lab {

void BarrierTightness::set_reference(const step::Simulation& sim, const std::vector<double>& ref_x,
                                     const std::vector<double>& ref_y) {
  const auto& p = sim.particles;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, dsum = 0.0;
  int64_t n = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.material[i] != spec_.clay) continue;
    const double x = ref_x[p.id[i]], y = ref_y[p.id[i]], r = p.r[i];
    x0 = std::min(x0, x - r);
    x1 = std::max(x1, x + r);
    y0 = std::min(y0, y - r);
    y1 = std::max(y1, y + r);
    dsum += 2.0 * r;
    ++n;
  }
  if (n == 0) return;
  dmean_ = dsum / static_cast<double>(n);
  const double cell = spec_.flow_cell_diameters * dmean_;
  grid_ = {x0,
           y0,
           x1,
           y1,
           std::max(1, static_cast<int>(std::lround((x1 - x0) / cell))),
           std::max(1, static_cast<int>(std::lround((y1 - y0) / cell)))};
  const core::Wall& plate = sim.walls[spec_.plate_wall];
  plate_x0_ = std::min(plate.p0.x, plate.p1.x);
  plate_x1_ = std::max(plate.p0.x, plate.p1.x);
  ref_x_ = ref_x;
  ref_y_ = ref_y;
  ready_ = true;
}

BarrierTightness::Reading BarrierTightness::read(const step::Simulation& sim) const {
  Reading out;
  const auto& p = sim.particles;
  std::vector<int32_t> index(p.size());
  for (size_t i = 0; i < p.size(); ++i) index[p.id[i]] = static_cast<int32_t>(i);
  for (const auto& e : sim.events) {
    if (e.material_i != spec_.clay || e.material_j != spec_.clay) continue;
    const int32_t i = index[e.id_i], j = index[e.id_j];
    const double gap = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]) - (p.r[i] + p.r[j]);
    const double nx = ref_x_[e.id_j] - ref_x_[e.id_i], ny = ref_y_[e.id_j] - ref_y_[e.id_i];
    const double len = std::hypot(nx, ny);  // (> 0 for two discs; 0 leaves t = 0)
    analysis::CrackSegment s;
    s.x = 0.5 * (ref_x_[e.id_i] + ref_x_[e.id_j]);
    s.y = 0.5 * (ref_y_[e.id_i] + ref_y_[e.id_j]);
    s.tx = len > 0.0 ? -ny / len : 0.0;
    s.ty = len > 0.0 ? nx / len : 0.0;
    s.length = (p.r[i] + p.r[j]) / std::sqrt(3.0);
    s.aperture = std::max(0.0, gap);
    if (s.aperture > 0.0) ++out.open;
    out.max_aperture = std::max(out.max_aperture, s.aperture);
    if (grid_.y1 - s.y < dmean_) out.max_aperture_top = std::max(out.max_aperture_top, s.aperture);
    if (s.y - grid_.y0 < dmean_)
      out.max_aperture_bottom = std::max(out.max_aperture_bottom, s.aperture);
    out.segments.push_back(s);
  }
  out.flow = analysis::solve_barrier_flow(grid_, spec_.clay_conductivity, out.segments, plate_x0_,
                                          plate_x1_);
  return out;
}

std::vector<double> BarrierTightness::segment_flows(const Reading& r) const {
  const int nx = grid_.nx, ny = grid_.ny;
  const double dx = (grid_.x1 - grid_.x0) / nx, dy = (grid_.y1 - grid_.y0) / ny;
  const auto& f = r.flow;
  std::vector<double> q(r.segments.size(), 0.0);
  for (size_t k = 0; k < r.segments.size(); ++k) {
    const auto& s = r.segments[k];
    if (!(s.aperture > 0.0)) continue;
    const int i = static_cast<int>(std::floor((s.x - grid_.x0) / dx));
    const int j = static_cast<int>(std::floor((s.y - grid_.y0) / dy));
    if (i < 0 || i >= nx || j < 0 || j >= ny) continue;
    const size_t c = static_cast<size_t>(j) * nx + i;
    // the segment's share of its cell's conductivity in each direction, times the flow the
    // cell carries that way (bounded by what the cell passes: an isolated crack carries little)
    const double w = analysis::cubic_law_transmissivity(s.aperture) * s.length / (dx * dy);
    q[k] = std::min(1.0, w * s.tx * s.tx / f.kxx[c]) * f.qx[c] +
           std::min(1.0, w * s.ty * s.ty / f.kyy[c]) * f.qy[c];
  }
  return q;
}

nlohmann::json BarrierTightness::crack_list(const Reading& r, const std::vector<int>& crack_of,
                                            const std::vector<double>& q) const {
  nlohmann::json out = nlohmann::json::array();
  std::vector<int> ids;
  for (int c : crack_of)
    if (c >= 0 && std::find(ids.begin(), ids.end(), c) == ids.end()) ids.push_back(c);
  for (int c : ids) {
    int bonds = 0, open = 0;
    double length = 0.0, al = 0.0, amax = 0.0, s2 = 0.0, c2 = 0.0, flow = 0.0, x = 0.0;
    double y0 = 1e300, y1 = -1e300;
    for (size_t k = 0; k < r.segments.size() && k < crack_of.size(); ++k) {
      if (crack_of[k] != c) continue;
      const auto& s = r.segments[k];
      ++bonds;
      open += s.aperture > 0.0;
      length += s.length;
      al += s.aperture * s.length;
      amax = std::max(amax, s.aperture);
      const double phi = std::atan2(s.ty, s.tx);  // an axis: averaged as 2 phi
      s2 += s.length * std::sin(2.0 * phi);
      c2 += s.length * std::cos(2.0 * phi);
      flow += q[k];
      x += s.x;
      y0 = std::min(y0, s.y);
      y1 = std::max(y1, s.y);
    }
    const double deg = std::abs(0.5 * std::atan2(s2, c2)) * 180.0 / 3.141592653589793;
    out.push_back({{"crack", c},
                   {"bonds", bonds},
                   {"open_segments", open},
                   {"length_m", length},
                   {"mean_aperture_m", length > 0.0 ? al / length : 0.0},
                   {"largest_aperture_m", amax},
                   {"orientation_deg", deg},  // 0: along the faces, 90: across the layer
                   {"x_m", bonds ? x / bonds : 0.0},
                   {"y_range_m", {y0, y1}},
                   {"flow_m3_per_s_per_m", flow}});
  }
  return out;
}

std::string BarrierTightness::segments_csv(const Reading& r, const std::vector<int>& crack_of,
                                           const std::vector<double>& q) const {
  std::ostringstream c;
  c.precision(8);
  c << "x_ref_m,y_ref_m,tx,ty,length_m,aperture_m,flow_m3_per_s_per_m,crack\n";
  for (size_t k = 0; k < r.segments.size(); ++k) {
    const auto& s = r.segments[k];
    c << s.x << "," << s.y << "," << s.tx << "," << s.ty << "," << s.length << "," << s.aperture
      << "," << q[k] << "," << (k < crack_of.size() ? crack_of[k] : -1) << "\n";
  }
  return c.str();
}

nlohmann::json BarrierTightness::summary(const Reading& final, const io::Table& history,
                                         std::string& report_line) const {
  using nlohmann::json;
  // the first history row of the lift at which k_eq passed the threshold
  double lost = -1.0, end = 0.0;
  const char* column = movement_names(spec_.movement).column;
  if (history.has("k_eq_m_per_s") && history.has(column) && history.has("stage")) {
    const auto& k = history.col("k_eq_m_per_s");
    const auto& d = history.col(column);
    const auto& stage = history.text_col("stage");
    for (size_t r = 0; r < k.size(); ++r) {
      if (stage[r] != spec_.lift_stage) continue;
      end = d[r];
      if (lost < 0.0 && k[r] > spec_.tightness_threshold) lost = d[r];
    }
  }
  const double H = grid_.y1 - grid_.y0, W = grid_.x1 - grid_.x0;
  char line[240];
  if (lost >= 0.0)
    std::snprintf(line, sizeof line,
                  "barrier: k_eq %.3g m/s at the end (intact clay %.3g, threshold %.3g): it "
                  "stopped sealing at %.2f cm\n",
                  final.flow.k_eq, spec_.clay_conductivity, spec_.tightness_threshold,
                  100.0 * lost);
  else
    std::snprintf(line, sizeof line,
                  "barrier: k_eq %.3g m/s at the end (intact clay %.3g, threshold %.3g): still "
                  "sealing at %.1f cm\n",
                  final.flow.k_eq, spec_.clay_conductivity, spec_.tightness_threshold, 100.0 * end);
  report_line = line;
  return {{"lift_stage", spec_.lift_stage},
          {"clay_conductivity_m_per_s", spec_.clay_conductivity},
          {"equivalent_conductivity_final_m_per_s", final.flow.k_eq},
          // per unit hydraulic gradient across the layer: k_eq W, and the part over the plate
          {"leakage_final_m3_per_s_per_m", final.flow.k_eq * W},
          {"leakage_over_plate_final_m3_per_s_per_m", final.flow.q_window * H},
          {"tightness_threshold_m_per_s", spec_.tightness_threshold},
          {"tightness_lost_displacement_m", lost >= 0.0 ? json(lost) : json(nullptr)},
          {"open_crack_segments", final.open},
          {"broken_clay_bonds_as_segments", final.segments.size()},
          {"largest_aperture_m", final.max_aperture},
          {"largest_aperture_top_face_m", final.max_aperture_top},
          {"largest_aperture_bottom_face_m", final.max_aperture_bottom},
          {"flow_grid_cells", {grid_.nx, grid_.ny}},
          {"clay_layer_box_m", {grid_.x0, grid_.y0, grid_.x1, grid_.y1}}};
}

}  // namespace claydem::lab
