#include "claydem/field/water_load.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <unordered_map>

namespace claydem::field {

namespace {

// The highest top (y + r) of the chosen particles in columns `width` wide (lowest: the
// highest -(y - r), minus the lowest bottom).
struct Columns {
  double x0 = 0.0, width = 1.0;
  std::vector<double> top;
  double at(double x) const {
    if (top.empty()) return -1e300;
    const auto k = static_cast<int64_t>(std::floor((x - x0) / width));
    double t = -1e300;  // the column and its two neighbours (an end near a column's edge)
    for (int64_t q = k - 1; q <= k + 1; ++q)
      if (q >= 0 && q < static_cast<int64_t>(top.size())) t = std::max(t, top[q]);
    return t;
  }
};

Columns columns_of(const core::Particles& p, double width, int32_t material, bool lowest = false) {
  Columns c;
  c.width = width;
  double lo = 1e300, hi = -1e300;
  for (size_t i = 0; i < p.size(); ++i) {
    if (material >= 0 && p.material[i] != material) continue;
    lo = std::min(lo, p.x[i]);
    hi = std::max(hi, p.x[i]);
  }
  if (!(hi >= lo)) return c;
  c.x0 = lo;
  c.top.assign(static_cast<size_t>((hi - lo) / width) + 1, -1e300);
  for (size_t i = 0; i < p.size(); ++i) {
    if (material >= 0 && p.material[i] != material) continue;
    const auto k = static_cast<size_t>((p.x[i] - lo) / width);
    c.top[k] = std::max(c.top[k], lowest ? p.r[i] - p.y[i] : p.y[i] + p.r[i]);
  }
  return c;
}

}  // namespace

namespace {

// The key of the pair of discs with ids a and b, in either order.
uint64_t pair_key(int32_t a, int32_t b) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(std::min(a, b))) << 32) |
         static_cast<uint32_t>(std::max(a, b));
}

// A face's two ends (s = -1, +1).
std::pair<double, double> face_end(const CrackFace& f, double s) {
  return {f.cx - s * 0.5 * f.length * f.ny, f.cy + s * 0.5 * f.length * f.nx};
}

// The faces of the broken clay bonds: open (a gap) or closed (touching: their contact's
// normal force). `index`: particle index by id.
std::vector<CrackFace> broken_faces(const step::Simulation& sim, int32_t clay,
                                    const std::vector<int32_t>& index) {
  const auto& p = sim.particles;
  const auto max_id = static_cast<int32_t>(index.size()) - 1;
  std::unordered_map<uint64_t, double> fn_of;
  for (const auto& e : sim.events)
    if (e.material_i == clay && e.material_j == clay) fn_of[pair_key(e.id_i, e.id_j)] = 0.0;
  const auto& c = sim.contacts;
  for (size_t k = 0; k < c.i.size(); ++k) {
    const auto it = fn_of.find(pair_key(p.id[c.i[k]], p.id[c.j[k]]));
    if (it != fn_of.end()) it->second = std::max(0.0, c.fn[k]);
  }
  std::vector<CrackFace> faces;
  for (const auto& e : sim.events) {
    if (e.material_i != clay || e.material_j != clay) continue;
    if (e.id_i < 0 || e.id_j < 0 || e.id_i > max_id || e.id_j > max_id) continue;
    const int32_t i = index[e.id_i], j = index[e.id_j];
    if (i < 0 || j < 0) continue;
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dist = std::hypot(dx, dy);
    if (!(dist > 0.0)) continue;
    const double gap = dist - p.r[i] - p.r[j];
    CrackFace f;
    f.open = gap > 0.0;
    f.gap = gap;
    if (!f.open) f.contact_force = fn_of[pair_key(e.id_i, e.id_j)];
    f.id_i = e.id_i;
    f.id_j = e.id_j;
    f.nx = dx / dist;
    f.ny = dy / dist;
    f.cx = p.x[i] + f.nx * (p.r[i] + 0.5 * std::max(gap, 0.0));
    f.cy = p.y[i] + f.ny * (p.r[i] + 0.5 * std::max(gap, 0.0));
    f.length = (p.r[i] + p.r[j]) / std::sqrt(3.0);
    faces.push_back(f);
  }
  return faces;
}

// Each face's neighbours: the faces with an end within `join` of one of its ends (a grid of
// cells of two diameters d over the faces' centres).
std::vector<std::vector<int32_t>> face_joins(const std::vector<CrackFace>& faces, double d,
                                             double join) {
  const size_t nf = faces.size();
  std::vector<std::vector<int32_t>> next(nf);
  const double cell = 2.0 * d + join;
  std::unordered_map<int64_t, std::vector<int32_t>> grid;
  auto key = [&](int64_t a, int64_t b) { return a * 2000003 + b; };
  for (size_t k = 0; k < nf; ++k)
    grid[key(static_cast<int64_t>(std::floor(faces[k].cx / cell)),
             static_cast<int64_t>(std::floor(faces[k].cy / cell)))]
        .push_back(static_cast<int32_t>(k));
  for (size_t k = 0; k < nf; ++k) {
    const CrackFace& a = faces[k];
    const auto gx = static_cast<int64_t>(std::floor(a.cx / cell));
    const auto gy = static_cast<int64_t>(std::floor(a.cy / cell));
    for (int64_t qx = gx - 1; qx <= gx + 1; ++qx)
      for (int64_t qy = gy - 1; qy <= gy + 1; ++qy) {
        const auto it = grid.find(key(qx, qy));
        if (it == grid.end()) continue;
        for (int32_t m : it->second) {
          if (static_cast<size_t>(m) <= k) continue;
          bool near = false;
          for (double sa : {-1.0, 1.0})
            for (double sb : {-1.0, 1.0}) {
              const auto [ax, ay] = face_end(a, sa);
              const auto [bx, by] = face_end(faces[m], sb);
              near = near || std::hypot(ax - bx, ay - by) <= join;
            }
          if (near) {
            next[k].push_back(m);
            next[m].push_back(static_cast<int32_t>(k));
          }
        }
      }
  }
  return next;
}

// The water's pressure at each face, were it to reach it, whether it gets in (an open face,
// or a closed one whose discs it pushes apart harder than they press on each other), and
// the filling: from the faces at the barrier's top surface along the joins.
void fill_faces(const step::Simulation& sim, int32_t clay, double head_m, double density, double d,
                double join, std::vector<CrackFace>& faces) {
  const auto& p = sim.particles;
  const size_t nf = faces.size();
  const std::vector<std::vector<int32_t>> next = face_joins(faces, d, join);
  const Columns clay_top = columns_of(p, 2.0 * d, clay), surface = columns_of(p, 2.0 * d, -1);
  const double g = std::hypot(sim.settings.gravity.x, sim.settings.gravity.y);
  std::vector<uint8_t> enters(nf, 0);
  for (size_t k = 0; k < nf; ++k) {
    CrackFace& f = faces[k];
    f.pressure = std::max(0.0, density * g * (surface.at(f.cx) + head_m - f.cy));
    enters[k] = f.open || f.pressure * f.length > f.contact_force;
  }
  std::vector<int32_t> todo;
  for (size_t k = 0; k < nf; ++k) {
    if (!enters[k]) continue;
    for (double s : {-1.0, 1.0}) {
      const auto [ex, ey] = face_end(faces[k], s);
      if (ey >= clay_top.at(ex) - join - 0.5 * d && !faces[k].wet) {
        faces[k].wet = true;
        todo.push_back(static_cast<int32_t>(k));
      }
    }
  }
  while (!todo.empty()) {
    const int32_t k = todo.back();
    todo.pop_back();
    for (int32_t m : next[k])
      if (enters[m] && !faces[m].wet) {
        faces[m].wet = true;
        todo.push_back(m);
      }
  }
  for (CrackFace& f : faces)
    if (!f.wet) f.pressure = 0.0;
}

// The water's pressure at each face from the barrier's steady seepage
// (field/crack_seepage.h): phi P - (1 - phi) D in metres of water, where it is positive and
// the water gets in (an open face, or a closed one it pushes apart harder than its discs
// press on each other); a face without a reading is dry.
void seep_faces(const step::Simulation& sim, double head_m, double density, double d,
                const std::vector<FaceSeepage>& seepage, std::vector<CrackFace>& faces) {
  const Columns surface = columns_of(sim.particles, 2.0 * d, -1);
  const double g = std::hypot(sim.settings.gravity.x, sim.settings.gravity.y);
  std::unordered_map<uint64_t, const FaceSeepage*> at;
  for (const FaceSeepage& s : seepage) at.emplace(pair_key(s.id_i, s.id_j), &s);
  for (CrackFace& f : faces) {
    const auto it = at.find(pair_key(f.id_i, f.id_j));
    f.pressure = 0.0;
    f.wet = false;
    if (it == at.end()) continue;
    const double phi = it->second->phi, D = it->second->height;
    const double P = surface.at(f.cx) + head_m - f.cy;
    const double p = density * g * (phi * P - (1.0 - phi) * D);
    // (below a nanometre of water, the solve's round-off of a zero pressure: none)
    if (!(p > density * g * 1e-9) || !(f.open || p * f.length > f.contact_force)) continue;
    f.pressure = p;
    f.wet = true;
  }
}

}  // namespace

WaterLoading water_loading(const step::Simulation& sim, int32_t clay, double head_m, double density,
                           double join_diameters, const std::vector<FaceSeepage>* seepage) {
  WaterLoading out;
  const auto& p = sim.particles;
  int32_t max_id = -1;
  for (size_t i = 0; i < p.size(); ++i) max_id = std::max(max_id, p.id[i]);
  std::vector<int32_t> index(static_cast<size_t>(max_id + 1), -1);
  for (size_t i = 0; i < p.size(); ++i) index[p.id[i]] = static_cast<int32_t>(i);
  out.fx.assign(index.size(), 0.0);
  out.fy.assign(index.size(), 0.0);
  double dsum = 0.0;
  int64_t nclay = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.material[i] != clay) continue;
    dsum += 2.0 * p.r[i];
    ++nclay;
  }
  if (nclay == 0) return out;
  const double d = dsum / static_cast<double>(nclay);
  out.faces = broken_faces(sim, clay, index);
  if (out.faces.empty()) return out;
  if (seepage != nullptr)
    seep_faces(sim, head_m, density, d, *seepage, out.faces);
  else
    fill_faces(sim, clay, head_m, density, d, join_diameters * d, out.faces);
  const Columns clay_top = columns_of(p, 2.0 * d, clay);
  const Columns clay_bottom = columns_of(p, 2.0 * d, clay, true);
  for (const CrackFace& f : out.faces) {
    // (a face open wider than it is long no longer bounds one crack between its two discs:
    // the water surrounds each, and its pressure on each sums to nothing)
    if (!f.wet || f.gap > f.length) continue;
    const double top = clay_top.at(f.cx), bottom = -clay_bottom.at(f.cx);
    const double depth = top > bottom ? std::clamp((top - f.cy) / (top - bottom), 0.0, 1.0) : 0.0;
    out.wet_depth_min = out.wet_faces == 0 ? depth : std::min(out.wet_depth_min, depth);
    out.wet_depth_max = std::max(out.wet_depth_max, depth);
    const double F = f.pressure * f.length;
    // the water pushes the two discs apart
    out.fx[f.id_i] -= F * f.nx;
    out.fy[f.id_i] -= F * f.ny;
    out.fx[f.id_j] += F * f.nx;
    out.fy[f.id_j] += F * f.ny;
    ++out.wet_faces;
    out.wet_length += f.length;
    out.force += F;
  }
  return out;
}

WaterLoadPart::WaterLoadPart(const scenario::Scenario& sc)
    : water_(sc.water), spec_(sc.cap_cover), tightness_(sc.cap_cover) {}

bool WaterLoadPart::seepage() const {
  return water_.pressure == scenario::WaterPressure::kSeepage;
}

void WaterLoadPart::stage_begins(run::StageView& v) {
  moving_ = v.name == spec_.lift_stage;
  if (moving_ && seepage() && water_.load_cracks) positions_by_id(v.sim, ref_x_, ref_y_);
  if (moving_) update(v.sim);
}

void WaterLoadPart::before_step(run::StageView& v) {
  // (v.n: the steps of the stage done; an update every update_every of them)
  if (moving_ && v.n > 0 && v.n % water_.update_every == 0) update(v.sim);
}

void WaterLoadPart::update(step::Simulation& sim) {
  if (!water_.load_cracks) return;
  std::vector<FaceSeepage> seep;
  if (seepage()) {
    if (!tightness_.ready()) tightness_.set_reference(sim, ref_x_, ref_y_);
    seep = face_seepage(tightness_, tightness_.read_flow(sim));
  }
  WaterLoading w = water_loading(sim, spec_.clay, water_.head, water_.density,
                                 spec_.crack_join_diameters, seepage() ? &seep : nullptr);
  ++updates_;
  wet_faces_ = w.wet_faces;
  force_ = w.force;
  wet_faces_max_ = std::max(wet_faces_max_, w.wet_faces);
  force_max_ = std::max(force_max_, w.force);
  wet_length_max_ = std::max(wet_length_max_, w.wet_length);
  if (w.wet_faces > 0) {
    depth_min_ = depth_min_ < 0.0 ? w.wet_depth_min : std::min(depth_min_, w.wet_depth_min);
    depth_max_ = std::max(depth_max_, w.wet_depth_max);
  }
  sim.set_applied_forces(std::move(w.fx), std::move(w.fy));
}

void WaterLoadPart::history_header(std::ostream& out) const {
  out << ",water_wet_faces,water_force_N_per_m";
}

void WaterLoadPart::history_row(std::ostream& out, const step::Simulation&) const {
  out << "," << wet_faces_ << "," << force_;
}

void WaterLoadPart::save_state(core::ByteWriter& w) const {
  w.pod<uint8_t>(moving_);
  w.pod(updates_);
  w.pod(wet_faces_);
  w.pod(wet_faces_max_);
  for (double d : {force_, force_max_, wet_length_max_, depth_min_, depth_max_}) w.pod(d);
  if (seepage()) {
    w.vec(ref_x_);
    w.vec(ref_y_);
  }
}

void WaterLoadPart::load_state(core::ByteReader& r, const step::Simulation&, const std::string&,
                               std::string&) {
  moving_ = r.pod<uint8_t>() != 0;
  updates_ = r.pod<int64_t>();
  wet_faces_ = r.pod<int>();
  wet_faces_max_ = r.pod<int>();
  for (double* d : {&force_, &force_max_, &wet_length_max_, &depth_min_, &depth_max_})
    *d = r.pod<double>();
  if (seepage()) {  // (the flow model's reference is rebuilt from them at the next update)
    r.vec(ref_x_);
    r.vec(ref_y_);
  }
}

void WaterLoadPart::finish(const step::Simulation& sim, run::RunEnd& end) {
  auto& s = end.summary;
  s["water_head_m"] = water_.head;
  s["water_loads_cracks"] = water_.load_cracks;
  s["water_pressure"] = seepage() ? "seepage" : "hydrostatic";
  s["water_updates"] = updates_;
  s["water_wet_faces_max"] = wet_faces_max_;
  s["water_wet_length_max_m"] = wet_length_max_;
  // (null: no face was ever in water)
  s["water_wet_depth_ratio_min"] =
      depth_min_ < 0.0 ? nlohmann::json(nullptr) : nlohmann::json(depth_min_);
  s["water_wet_depth_ratio_max"] =
      depth_max_ < 0.0 ? nlohmann::json(nullptr) : nlohmann::json(depth_max_);
  s["water_force_max_N_per_m"] = force_max_;
  s["water_work_J"] = sim.energies().applied_work;
  char depths[96] = "";
  if (depth_max_ >= 0.0)
    std::snprintf(depths, sizeof depths, ", from %.0f to %.0f %% of the clay's depth",
                  100.0 * depth_min_, 100.0 * depth_max_);
  char line[320];
  std::snprintf(line, sizeof line,
                "water: %.2f m ponded%s; at most %d open faces in water (%.3f m%s), pushing with "
                "%.3g N/m; its work %.3g J/m\n",
                water_.head,
                !water_.load_cracks ? ""
                : seepage()         ? ", loading the cracks at the barrier's seepage pressure"
                                    : ", loading the cracks hydrostatically",
                wet_faces_max_, wet_length_max_, depths, force_max_, sim.energies().applied_work);
  end.report_text += line;
}

}  // namespace claydem::field
