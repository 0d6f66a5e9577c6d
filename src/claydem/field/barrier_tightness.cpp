#include "claydem/field/barrier_tightness.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "claydem/analysis/average_stress.h"
#include "claydem/analysis/packing_dual.h"
#include "claydem/io/number_text.h"
#include "claydem/scenario/base_movement.h"

namespace claydem::field {

void BarrierTightness::set_reference(const step::Simulation& sim, const std::vector<double>& ref_x,
                                     const std::vector<double>& ref_y) {
  const auto& p = sim.particles;
  // every loop over the particles in the order of their ids: the reference is the same
  // whatever the particles' order in memory when it is taken (after a resume, later)
  std::vector<int32_t> by_id(p.size());
  for (size_t i = 0; i < p.size(); ++i) by_id[i] = static_cast<int32_t>(i);
  std::sort(by_id.begin(), by_id.end(), [&](int32_t a, int32_t b) { return p.id[a] < p.id[b]; });
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, dsum = 0.0;
  int64_t n = 0;
  for (const int32_t i : by_id) {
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
  options_ = {};
  options_.join_tolerance_m = spec_.crack_join_diameters * dmean_;
  options_.window_x0 = plate_x0_;
  options_.window_x1 = plate_x1_;
  set_interface(sim, by_id, ref_x, ref_y, cell);
  set_faces(sim, by_id, ref_x, ref_y);
  ref_x_ = ref_x;
  ref_y_ = ref_y;
  ready_ = true;
  set_interface_gaps(sim, ref_y);
}

// The layer under the barrier, from its reference bottom, and the interface's particles per
// flow column (the clay's lowest discs, the layer's highest).
void BarrierTightness::set_interface(const step::Simulation& sim, const std::vector<int32_t>& by_id,
                                     const std::vector<double>& ref_x,
                                     const std::vector<double>& ref_y, double cell) {
  const auto& p = sim.particles;
  const double x0 = grid_.x0, x1 = grid_.x1, y0 = grid_.y0;
  bottom_ids_.assign(grid_.nx, {});
  below_ids_.assign(grid_.nx, {});
  ref_gap_.assign(grid_.nx, 0.0);
  if (spec_.sand >= 0 && spec_.below_conductivity > 0.0) {
    double below_bottom = 1e300, below_top = -1e300, below_d = 0.0;
    int64_t nb = 0;
    for (const int32_t i : by_id)
      if (p.material[i] == spec_.sand) {
        below_bottom = std::min(below_bottom, ref_y[p.id[i]] - p.r[i]);
        below_top = std::max(below_top, ref_y[p.id[i]] + p.r[i]);
        below_d += 2.0 * p.r[i];
        ++nb;
      }
    if (nb > 0 && below_bottom < y0) {
      options_.below.thickness_m = y0 - below_bottom;
      options_.below.conductivity = spec_.below_conductivity;
      options_.below.interface_conductivity = spec_.interface_conductivity;
      // rows four clay cells tall: the layer under the barrier conducts far more than the clay
      options_.below.ny =
          std::max(2, static_cast<int>(std::lround(options_.below.thickness_m / (4.0 * cell))));
      below_d /= static_cast<double>(nb);
      const double dx = (x1 - x0) / grid_.nx;
      for (const int32_t i : by_id) {
        const double x = ref_x[p.id[i]], y = ref_y[p.id[i]], r = p.r[i];
        const int col = std::clamp(static_cast<int>(std::floor((x - x0) / dx)), 0, grid_.nx - 1);
        if (x < x0 || x > x1) continue;
        if (p.material[i] == spec_.clay && y - r < y0 + dmean_)
          bottom_ids_[col].push_back(p.id[i]);
        else if (p.material[i] == spec_.sand && y + r > below_top - below_d)
          below_ids_[col].push_back(p.id[i]);
      }
    }
  }
}

// The faces between neighbour clay discs (the packing's Delaunay edges), their cracks'
// reference geometry and which of them were ever bonded.
void BarrierTightness::set_faces(const step::Simulation& sim, const std::vector<int32_t>& by_id,
                                 const std::vector<double>& ref_x,
                                 const std::vector<double>& ref_y) {
  const auto& p = sim.particles;
  const double y0 = grid_.y0, y1 = grid_.y1;
  // the faces between neighbour clay discs (the packing's Delaunay edges) and their cracks'
  // reference geometry: from void centroid to void centroid, or to the top or bottom face
  std::vector<double> cxs, cys, crs;
  std::vector<int32_t> cid;
  for (const int32_t i : by_id)
    if (p.material[i] == spec_.clay) {
      cxs.push_back(ref_x[p.id[i]]);
      cys.push_back(ref_y[p.id[i]]);
      crs.push_back(p.r[i]);
      cid.push_back(p.id[i]);
    }
  dual_ = analysis::packing_dual(cxs, cys, crs);
  clay_index_.assign(ref_x.size(), -1);
  for (size_t k = 0; k < cid.size(); ++k) clay_index_[cid[k]] = static_cast<int32_t>(k);
  const contact::PairLaw& law = sim.law(spec_.clay, spec_.clay);
  faces_.clear();
  faces_.reserve(dual_.edges.size());
  for (const auto& e : dual_.edges) {
    Face f;
    f.id_i = cid[e.a];
    f.id_j = cid[e.b];
    const double ax = dual_.cx[e.t0], ay = dual_.cy[e.t0];
    double bx = 0.5 * (cxs[e.a] + cxs[e.b]), by = 0.5 * (cys[e.a] + cys[e.b]);
    if (e.t1 >= 0) {
      bx = dual_.cx[e.t1];
      by = dual_.cy[e.t1];
    } else if (y1 - by < dmean_) {
      by = y1;
    } else if (by - y0 < dmean_) {
      by = y0;
    }
    const double L = std::hypot(bx - ax, by - ay);
    f.seg = {0.5 * (ax + bx),
             0.5 * (ay + by),
             L > 0.0 ? (bx - ax) / L : 0.0,
             L > 0.0 ? (by - ay) / L : 0.0,
             L,
             0.0};
    const double d = std::hypot(cxs[e.b] - cxs[e.a], cys[e.b] - cys[e.a]);
    f.gap_ref = d - (crs[e.a] + crs[e.b]);
    // an unbonded face opens a crack once it has opened by more than a bond between the two
    // discs would have stretched before breaking: Cn / kn
    const double R = law.bond_diameter.strength_radius(std::min(crs[e.a], crs[e.b]));
    f.stretch_max = law.bondable() && law.kn > 0.0 ? law.an * R / law.kn : 1e300;
    faces_.push_back(f);
  }
  // bonded: every bond installed, whether it holds (a contact with a bond, or that had one)
  // or broke (a failure event)
  auto bonded = [&](int32_t id_a, int32_t id_b) {
    const int32_t a = clay_index_[id_a], b = clay_index_[id_b];
    const int32_t e = a >= 0 && b >= 0 ? dual_.find(a, b) : -1;
    if (e >= 0) faces_[e].bonded = true;
  };
  const auto& c = sim.contacts;
  for (size_t k = 0; k < c.size(); ++k)
    if (c.flags[k] & (contact::kBonded | contact::kWasBonded)) bonded(p.id[c.i[k]], p.id[c.j[k]]);
  for (const auto& e : sim.events) bonded(e.id_i, e.id_j);
}

// The reference gap of the interface, per column.
void BarrierTightness::set_interface_gaps(const step::Simulation& sim,
                                          const std::vector<double>& ref_y) {
  const auto& p = sim.particles;
  std::vector<int32_t> index(p.size());
  for (size_t i = 0; i < p.size(); ++i) index[p.id[i]] = static_cast<int32_t>(i);
  for (int c = 0; c < grid_.nx; ++c) {
    double lo = 1e300, hi = -1e300;
    for (int32_t id : bottom_ids_[c]) lo = std::min(lo, ref_y[id] - p.r[index[id]]);
    for (int32_t id : below_ids_[c]) hi = std::max(hi, ref_y[id] + p.r[index[id]]);
    ref_gap_[c] = lo - hi;
  }
}

std::vector<analysis::CrackSegment> BarrierTightness::with_law(
    const Reading& r, const analysis::HydraulicApertureLaw& law) const {
  std::vector<analysis::CrackSegment> all = r.segments;
  for (size_t k = 0; k < all.size(); ++k)
    all[k].aperture = law(r.gap[k], r.normal_stress.empty() ? 0.0 : r.normal_stress[k]);
  for (analysis::CrackSegment c : r.interface) {
    c.aperture = law(c.aperture, 0.0);
    all.push_back(c);
  }
  return all;
}

BarrierTightness::Reading BarrierTightness::read(const step::Simulation& sim, bool without,
                                                 bool stresses) const {
  Reading out = flow_of(sim, stresses);
  std::vector<analysis::CrackSegment> all = out.segments;
  all.insert(all.end(), out.interface.begin(), out.interface.end());
  for (size_t k = out.segments.size(); k < all.size(); ++k)
    all[k].aperture = spec_.aperture(all[k].aperture, 0.0);
  out.seal = analysis::seal_ligament(out.flow, grid_, spec_.clay_conductivity, all, options_,
                                     without, kLigamentSearchGrains * dmean_);
  return out;
}

BarrierTightness::Reading BarrierTightness::read_flow(const step::Simulation& sim) const {
  return flow_of(sim, false);
}

BarrierTightness::Reading BarrierTightness::flow_of(const step::Simulation& sim,
                                                    bool stresses) const {
  Reading out;
  const auto& p = sim.particles;
  std::vector<int32_t> index(p.size());
  for (size_t i = 0; i < p.size(); ++i) index[p.id[i]] = static_cast<int32_t>(i);
  const bool with_stress = stresses || spec_.aperture.closure_stress_Pa > 0.0;
  const auto stress =
      with_stress ? analysis::particle_stresses(sim) : std::vector<analysis::Stress2>{};
  // the two discs' stress across a crack between them (its normal: from i to j)
  auto stress_across = [&](int32_t i, int32_t j, double ux, double uy) {
    if (!with_stress) return 0.0;
    double sn = 0.0;
    for (int32_t q : {i, j})
      sn += 0.5 * (stress[q].xx * ux * ux + stress[q].yy * uy * uy + 2.0 * stress[q].xy * ux * uy);
    return sn;
  };
  auto add = [&](const analysis::CrackSegment& geometry, double gap, int32_t failure, int32_t i,
                 int32_t j) {
    analysis::CrackSegment s = geometry;
    s.aperture = gap;
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], d = std::hypot(dx, dy);
    out.normal_stress.push_back(d > 0.0 ? stress_across(i, j, dx / d, dy / d) : 0.0);
    if (gap > 0.0) ++out.open;
    out.max_aperture = std::max(out.max_aperture, gap);
    if (grid_.y1 - s.y < dmean_) out.max_aperture_top = std::max(out.max_aperture_top, gap);
    if (s.y - grid_.y0 < dmean_) out.max_aperture_bottom = std::max(out.max_aperture_bottom, gap);
    out.gap.push_back(gap);
    out.ids.emplace_back(p.id[i], p.id[j]);
    out.failure.push_back(failure);
    out.segments.push_back(s);
  };
  // the clay-clay failures, in the order of the events, by face
  std::vector<int32_t> broken(faces_.size(), -1);
  int32_t failure = 0;
  for (const auto& e : sim.events) {
    if (e.material_i != spec_.clay || e.material_j != spec_.clay) continue;
    const int32_t a = clay_index_[e.id_i], b = clay_index_[e.id_j];
    const int32_t f = a >= 0 && b >= 0 ? dual_.find(a, b) : -1;
    if (f >= 0) {
      broken[f] = failure++;
      continue;
    }
    // a failure between two discs that are not neighbours in the triangulation: its crack
    // across the bond, as long as the face between two touching discs of a hexagonal packing
    const int32_t i = index[e.id_i], j = index[e.id_j];
    const double nx = ref_x_[e.id_j] - ref_x_[e.id_i], ny = ref_y_[e.id_j] - ref_y_[e.id_i];
    const double len = std::hypot(nx, ny);
    const analysis::CrackSegment g{0.5 * (ref_x_[e.id_i] + ref_x_[e.id_j]),
                                   0.5 * (ref_y_[e.id_i] + ref_y_[e.id_j]),
                                   len > 0.0 ? -ny / len : 0.0,
                                   len > 0.0 ? nx / len : 0.0,
                                   (p.r[i] + p.r[j]) / std::sqrt(3.0),
                                   0.0};
    const double gap = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]) - (p.r[i] + p.r[j]);
    add(g, std::max(0.0, gap), failure++, i, j);
  }
  // every face of a broken bond, and every unbonded face opened past a bond's stretch
  for (size_t k = 0; k < faces_.size(); ++k) {
    const Face& f = faces_[k];
    if (f.bonded && broken[k] < 0) continue;  // an intact bond
    const int32_t i = index[f.id_i], j = index[f.id_j];
    const double gap = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]) - (p.r[i] + p.r[j]);
    if (broken[k] >= 0) {
      add(f.seg, std::max(0.0, gap), broken[k], i, j);
      continue;
    }
    const double opening = gap - std::max(0.0, f.gap_ref);
    if (opening > f.stretch_max) {
      add(f.seg, opening, -1, i, j);
      ++out.opened_unbonded;
    }
  }
  // where the barrier came off the layer under it: a channel along its bottom face
  const double dx = (grid_.x1 - grid_.x0) / grid_.nx;
  for (int c = 0; c < grid_.nx; ++c) {
    if (bottom_ids_[c].empty() || below_ids_[c].empty()) continue;
    double lo = 1e300, hi = -1e300;
    for (int32_t id : bottom_ids_[c]) lo = std::min(lo, p.y[index[id]] - p.r[index[id]]);
    for (int32_t id : below_ids_[c]) hi = std::max(hi, p.y[index[id]] + p.r[index[id]]);
    const double gap = lo - hi - ref_gap_[c];
    if (!(gap > 0.0)) continue;
    out.interface.push_back({grid_.x0 + (c + 0.5) * dx, grid_.y0, 1.0, 0.0, dx, gap});
    ++out.interface_channels;
    out.max_interface_gap = std::max(out.max_interface_gap, gap);
  }
  const std::vector<analysis::CrackSegment> all = with_law(out, spec_.aperture);
  for (size_t k = 0; k < out.segments.size(); ++k) {
    out.segments[k].aperture = all[k].aperture;
    out.max_hydraulic_aperture = std::max(out.max_hydraulic_aperture, all[k].aperture);
  }
  out.flow = analysis::solve_barrier_flow(grid_, spec_.clay_conductivity, all, options_);
  return out;
}

double BarrierTightness::k_eq_with(const Reading& r,
                                   const analysis::HydraulicApertureLaw& law) const {
  return analysis::solve_barrier_flow(grid_, spec_.clay_conductivity, with_law(r, law), options_)
      .k_eq;
}

}  // namespace claydem::field
