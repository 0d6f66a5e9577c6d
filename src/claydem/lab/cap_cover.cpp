#include "claydem/lab/cap_cover.h"

#include <omp.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "claydem/analysis/cracks.h"
#include "claydem/io/output_dir.h"
#include "claydem/io/render_png.h"
#include "claydem/lab/base_movement.h"
#include "claydem/lab/cover_report.h"
#include "claydem/lab/figures.h"

namespace claydem::lab {

namespace {
// The paper's figures (section "Application to a real case") and the field test (Camp 2008).
constexpr double kFieldFirstCrack_m = 0.02, kFieldFinalLoad_kPa = 42.0, kFieldEnd_m = 0.25;
constexpr double kPaperFirstCrack_m = 0.017, kPaperFinalLoad_kPa = 40.0, kPaperEnd_m = 0.19;
// the limiting distortion (settlement / half the trough width) of compacted clay barriers in
// centrifuge tests (Rajesh & Viswanadham 2010)
constexpr double kCentrifugeDistortion = 0.07;
}  // namespace

CapCoverReport::CapCoverReport(const spec::CapCoverSpec& spec, const io::OutputDir& dir)
    : spec_(spec), dir_(dir) {
  if (spec_.frame_every > 0.0) std::filesystem::create_directories(dir_.path("frames"));
}

double CapCoverReport::displacement(const step::Simulation& sim) const {
  const double up = sim.walls[spec_.plate_wall].displacement.y - y0_plate_;
  return spec::base_rises(spec_.movement) ? up : -up;  // settlement: downwards
}

double CapCoverReport::load_kPa(const step::Simulation& sim) const {
  // the particles push the base down: force.y < 0
  if (spec_.moving_walls.empty())
    return -sim.walls[spec_.plate_wall].force.y / spec_.plate_width / 1000.0;
  double f = 0.0;
  for (int32_t w : spec_.moving_walls) f += sim.walls[w].force.y;
  return -f / spec_.plate_width / 1000.0;
}

void CapCoverReport::stage_started(const step::Simulation& sim, const std::string& stage) {
  draw_frames();
  lifting_ = stage == spec_.lift_stage;
  if (!lifting_) return;
  lifted_ = true;
  y0_plate_ = sim.walls[spec_.plate_wall].displacement.y;
  weight_kPa_ = load_kPa(sim);
  const auto& p = sim.particles;
  ref_x_.assign(p.size(), 0.0);
  ref_y_.assign(p.size(), 0.0);
  for (size_t i = 0; i < p.size(); ++i) {
    ref_x_[p.id[i]] = p.x[i];
    ref_y_[p.id[i]] = p.y[i];
  }
  flow_.set_reference(sim, ref_x_, ref_y_);
  curve_d_ = {0.0};
  curve_load_ = {weight_kPa_};
  next_sample_ = 0.001;
  next_frame_ = 0.0;
}

void CapCoverReport::observe(const step::Simulation& sim) {
  const double d = lifting_ ? displacement(sim) : 0.0;
  while (event_disp_.size() < sim.events.size()) event_disp_.push_back(d);
  if (!lifting_) return;
  acc_load_ += load_kPa(sim);
  ++acc_n_;
  if (d >= next_sample_) {
    curve_d_.push_back(d);
    curve_load_.push_back(acc_load_ / acc_n_);
    acc_load_ = 0.0;
    acc_n_ = 0;
    next_sample_ += 0.001;
  }
  if (spec_.frame_every > 0.0 && d >= next_frame_) {
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%03d.png", frame_++);
    char title[160];
    std::snprintf(title, sizeof title, "%s %.1f cm, load %.1f kN/m2, %lld broken bonds",
                  movement_names(spec_.movement).words, 100 * d, load_kPa(sim),
                  static_cast<long long>(sim.broken_tensile + sim.broken_shear));
    pending_.emplace_back(io::picture_of(sim, title), name);
    frames_.push_back({d, name});
    next_frame_ += spec_.frame_every;
    if (pending_.size() >= static_cast<size_t>(std::max(1, omp_get_max_threads()))) draw_frames();
  }
}

// One picture per thread (a frame takes about 0.1 s on one; the step's threads are idle
// meanwhile): with 2 threads the 26 frames of the cap cover (0 to 25 cm) cost half the wall time.
void CapCoverReport::draw_frames() {
  const int64_t n = static_cast<int64_t>(pending_.size());
  if (n == 0) return;
  std::vector<std::string> paths(n), errors(n);
  for (int64_t k = 0; k < n; ++k) paths[k] = dir_.path(pending_[k].second);
#pragma omp parallel for schedule(static, 1) if (n > 1)
  for (int64_t k = 0; k < n; ++k) {
    try {
      io::draw_picture(pending_[k].first, paths[k]);
    } catch (const std::exception& e) {
      errors[k] = e.what();
    }
  }
  pending_.clear();
  for (const auto& e : errors)
    if (!e.empty()) throw std::runtime_error(e);
}

void CapCoverReport::save_state(core::ByteWriter& w) const {
  w.tag("cap_cover");
  w.pod(lifting_);
  w.pod(lifted_);
  w.pod(y0_plate_);
  w.pod(weight_kPa_);
  w.vec(ref_x_);
  w.vec(ref_y_);
  w.vec(event_disp_);
  w.vec(curve_d_);
  w.vec(curve_load_);
  w.pod(acc_load_);
  w.pod(acc_n_);
  w.pod(next_sample_);
  w.pod(next_frame_);
  w.pod(frame_);
  w.pod<uint64_t>(frames_.size());
  for (const auto& [d, name] : frames_) {
    w.pod(d);
    w.str(name);
  }
}

void CapCoverReport::load_state(core::ByteReader& r, const std::string& from_dir,
                                std::string& missing) {
  r.tag("cap_cover");
  r.pod(lifting_);
  r.pod(lifted_);
  r.pod(y0_plate_);
  r.pod(weight_kPa_);
  r.vec(ref_x_);
  r.vec(ref_y_);
  r.vec(event_disp_);
  r.vec(curve_d_);
  r.vec(curve_load_);
  r.pod(acc_load_);
  r.pod(acc_n_);
  r.pod(next_sample_);
  r.pod(next_frame_);
  r.pod(frame_);
  if (ref_x_.size() != ref_y_.size() || curve_d_.size() != curve_load_.size() ||
      (lifted_ && curve_d_.empty()))
    throw core::TruncatedError("inconsistent state: the cap-cover curve or reference positions");
  const uint64_t n = r.pod<uint64_t>();
  frames_.clear();
  for (uint64_t k = 0; k < n; ++k) {
    const double d = r.pod<double>();
    std::string name = r.str();
    if (name.find("..") != std::string::npos || name.rfind("frames/", 0) != 0)
      throw core::TruncatedError("inconsistent state: a frame name outside frames/");
    std::error_code ec;
    std::filesystem::copy_file(std::filesystem::path(from_dir) / name, dir_.path(name),
                               std::filesystem::copy_options::overwrite_existing, ec);
    if (ec) missing += (missing.empty() ? "" : ", ") + name;
    frames_.push_back({d, std::move(name)});
  }
}

std::string CapCoverReport::progress(const StageView& v) const {
  if (!lifted_ || v.name != spec_.lift_stage) return {};
  char b[80];
  std::snprintf(b, sizeof b, "%s %.1f cm", movement_names(spec_.movement).words,
                100.0 * displacement(v.sim));
  return b;
}

void CapCoverReport::history_header(std::ostream& out) const {
  const MovementNames n = movement_names(spec_.movement);
  out << "," << n.column << "," << n.load_column
      << ",k_eq_m_per_s,open_crack_segments,"
         "largest_aperture_m,largest_aperture_top_face_m,largest_aperture_bottom_face_m,"
         "seal_ligament_m,k_eq_without_ligament_m_per_s";
}

void CapCoverReport::history_row(std::ostream& out, const step::Simulation& sim) const {
  out << "," << (lifted_ ? displacement(sim) : 0.0) << "," << load_kPa(sim) << ",";
  if (!lifted_) {  // no reference state, no cracks counted yet: the intact clay
    out << spec_.clay_conductivity << ",0,0,0,0,nan,nan";
    return;
  }
  if (!flow_.ready()) flow_.set_reference(sim, ref_x_, ref_y_);
  const BarrierTightness::Reading b = flow_.read(sim);
  out << b.flow.k_eq << "," << b.open << "," << b.max_aperture << "," << b.max_aperture_top << ","
      << b.max_aperture_bottom << "," << b.seal.length_m << ",";
  if (b.seal.k_eq_without >= 0.0)
    out << b.seal.k_eq_without;
  else
    out << "nan";
}

nlohmann::json CapCoverReport::finish(const step::Simulation& sim, std::string& text) {
  using nlohmann::json;
  draw_frames();
  const auto& p = sim.particles;
  json out;
  if (!lifted_) return out;
  const MovementNames names = movement_names(spec_.movement);
  const bool plate = spec::base_rises(spec_.movement);  // the bursting test's figures
  // reference clay layer
  double bottom = 1e300, top = -1e300, dsum = 0.0;
  int64_t nclay = 0;
  std::vector<double> r_of(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    r_of[p.id[i]] = p.r[i];
    if (p.material[i] != spec_.clay) continue;
    bottom = std::min(bottom, ref_y_[p.id[i]] - p.r[i]);
    top = std::max(top, ref_y_[p.id[i]] + p.r[i]);
    dsum += 2 * p.r[i];
    ++nclay;
  }
  const double dmean = nclay ? dsum / nclay : 0.0;
  const double link = spec_.crack_link_diameters * dmean;
  // clay-clay failures in time order, at reference positions
  std::vector<analysis::Failure> f;
  int64_t tensile = 0, shear = 0, in_sand = 0;
  for (size_t k = 0; k < sim.events.size(); ++k) {
    const auto& e = sim.events[k];
    if (spec_.sand >= 0 && (e.material_i == spec_.sand || e.material_j == spec_.sand)) ++in_sand;
    if (e.material_i != spec_.clay || e.material_j != spec_.clay) continue;
    const bool t = e.mode == step::FailureMode::kTensile;
    (t ? tensile : shear)++;
    f.push_back({0.5 * (ref_x_[e.id_i] + ref_x_[e.id_j]), 0.5 * (ref_y_[e.id_i] + ref_y_[e.id_j]),
                 k < event_disp_.size() ? event_disp_[k] : 0.0, t});
  }
  const analysis::Cracks cr =
      analysis::find_cracks(f, link, spec_.crack_min_bonds, bottom, top, dmean);
  {  // every clay failure with its reference position and crack (-1: isolated)
    std::ostringstream c;
    c << "index,x_ref_m,y_ref_m," << names.column << ",mode,crack\n";
    c.precision(8);
    for (size_t k = 0; k < f.size(); ++k)
      c << k << "," << f[k].x << "," << f[k].y << "," << f[k].disp << ","
        << (f[k].tensile ? "tensile" : "shear") << "," << cr.crack_of[k] << "\n";
    io::write_file_atomic(dir_.path("cracks.csv"), c.str());
  }
  const double crack_confirmed = cr.first_confirmed, through = cr.through, depth = cr.depth_ratio;
  const int ncracks = cr.count;
  // load curve figures
  size_t imax = 0;
  for (size_t k = 0; k < curve_load_.size(); ++k)
    if (curve_load_[k] > curve_load_[imax]) imax = k;
  const double final_load = curve_load_.back(), final_disp = curve_d_.back();
  const analysis::Failure* fc = cr.first >= 0 ? &f[cr.first] : nullptr;
  // like for like: the load at the paper DEM's end (19 cm), the load curve's sample there
  double load_19 = -1.0;
  for (size_t k = 0; k < curve_d_.size() && load_19 < 0.0; ++k)
    if (curve_d_[k] >= kPaperEnd_m - 1e-9) load_19 = curve_load_[k];
  // where a crack lies across the plate: in the axial part (|x| <= a quarter of the plate
  // width), at an edge (within a quarter of the width of x = +-w/2), or beyond
  const double w = spec_.plate_width;
  auto place = [&](double x) {
    const double ax = std::abs(x);
    return ax <= 0.25 * w ? "axial" : ax <= 0.75 * w ? "edge" : "beyond";
  };
  const double thick = top - bottom;
  std::map<int, std::pair<double, int>> crack_x;  // crack -> (sum of x, failures)
  for (size_t k = 0; k < f.size(); ++k)
    if (cr.crack_of[k] >= 0) {
      crack_x[cr.crack_of[k]].first += f[k].x;
      ++crack_x[cr.crack_of[k]].second;
    }
  int n_axial = 0, n_edge = 0, n_beyond = 0;
  for (const auto& [c, sx] : crack_x) {
    const std::string p = place(sx.first / sx.second);
    (p == "axial" ? n_axial : p == "edge" ? n_edge : n_beyond)++;
  }
  out = {
      {"first_crack_displacement_m", fc ? json(fc->disp) : json(nullptr)},
      {"first_crack_confirmed_at_m", crack_confirmed >= 0 ? json(crack_confirmed) : json(nullptr)},
      {"first_crack_mode", fc ? json(fc->tensile ? "tensile" : "shear") : json(nullptr)},
      {"first_crack_x_m", fc ? json(fc->x) : json(nullptr)},
      {"first_crack_place", fc ? json(place(fc->x)) : json(nullptr)},
      {"first_crack_offset_ratio", fc ? json(std::abs(fc->x) / (0.5 * w)) : json(nullptr)},
      {"first_crack_y_m", fc ? json(fc->y) : json(nullptr)},
      // the face of the clay its earliest failure is nearer to, and its depth from the top
      {"first_crack_face",
       fc ? json(top - fc->y < fc->y - bottom ? "top" : "bottom") : json(nullptr)},
      {"first_crack_depth_ratio", fc ? json((top - fc->y) / thick) : json(nullptr)},
      {"load_at_19_cm_kPa", load_19 >= 0.0 ? json(load_19) : json(nullptr)},
      {"cracks_axial", n_axial},
      {"cracks_at_plate_edges", n_edge},
      {"cracks_beyond_plate", n_beyond},
      {"first_failure_displacement_m", f.empty() ? json(nullptr) : json(f[0].disp)},
      {"weight_load_kPa", weight_kPa_},
      {"final_load_kPa", final_load},
      {"final_displacement_m", final_disp},
      {"max_load_kPa", curve_load_[imax]},
      {"displacement_at_max_load_m", curve_d_[imax]},
      {"broken_bonds_tensile", tensile},
      {"broken_bonds_shear", shear},
      {"broken_bonds_in_sand", in_sand},
      {"bonds_yielded_in_shear", sim.bonds_yielded()},
      {"cracks", ncracks},
      {"crack_depth_ratio", depth},
      {"through_crack_displacement_m", through >= 0 ? json(through) : json(nullptr)},
      {"clay_layer_m", {bottom, top}},
      {"clay_mean_diameter_m", dmean},
      {"crack_link_distance_m", link},
      {"reference",
       {{"field",
         {{"first_crack_m", kFieldFirstCrack_m},
          {"final_load_kPa", kFieldFinalLoad_kPa},
          {"end_displacement_m", kFieldEnd_m}}},
        {"paper_dem",
         {{"first_crack_m", kPaperFirstCrack_m},
          {"final_load_kPa", kPaperFinalLoad_kPa},
          {"end_displacement_m", kPaperEnd_m}}}}}};
  // shear damage at the end, by place across the moving base: the clay bonds that broke in
  // shear, and those kept but sliding at their shear limit (yielded), at their pair's
  // reference midpoint
  {
    json sh = {{"axial", 0}, {"edge", 0}, {"beyond", 0}}, yd = sh;
    for (const auto& fk : f)
      if (!fk.tensile) sh[place(fk.x)] = sh[place(fk.x)].get<int>() + 1;
    const auto& c = sim.contacts;
    for (size_t k = 0; k < c.size(); ++k) {
      const uint8_t fl = c.flags[k];
      if (!(fl & contact::kBonded) || !(fl & contact::kYielded)) continue;
      if (p.material[c.i[k]] != spec_.clay || p.material[c.j[k]] != spec_.clay) continue;
      const double x = 0.5 * (ref_x_[p.id[c.i[k]]] + ref_x_[p.id[c.j[k]]]);
      yd[place(x)] = yd[place(x)].get<int>() + 1;
    }
    out["shear_damage"] = {{"broken_in_shear", sh}, {"yielded_in_shear", yd}};
  }
  out["movement"] = names.mode;
  out["movement_width_m"] = w;
  if (!plate) {  // the paper's and the field's figures are the plate test's
    out.erase("load_at_19_cm_kPa");
    out["reference"] = {{"centrifuge", {{"limiting_distortion", kCentrifugeDistortion}}}};
  }
  // the barrier's tightness at the end, and where it stopped sealing (history.csv's rows)
  std::string barrier_line;
  {
    if (!flow_.ready()) flow_.set_reference(sim, ref_x_, ref_y_);
    const BarrierTightness::Reading final = flow_.read(sim, true, true);
    const io::Table h = io::read_csv(dir_.path("history.csv"));
    const json b = flow_.summary(final, h, barrier_line);
    for (auto it = b.begin(); it != b.end(); ++it) out[it.key()] = it.value();
    const std::vector<double> q = flow_.segment_flows(final);
    out["crack_list"] = flow_.crack_list(final, cr.crack_of, q);
    // the barrier at each snapshot of frames/: the first history row of the lift at or past
    // the frame's displacement
    json at_frames = json::array();
    if (h.has("stage") && h.has("k_eq_m_per_s")) {
      const auto& stage = h.text_col("stage");
      const auto& d = h.col(names.column);
      size_t r = 0;
      for (const auto& [fd, name] : frames_) {
        while (r < h.rows() && (stage[r] != spec_.lift_stage || d[r] < fd - 1e-12)) ++r;
        if (r >= h.rows()) break;
        at_frames.push_back(
            {{"frame", name},
             {names.column, d[r]},
             {"k_eq_m_per_s", h.col("k_eq_m_per_s")[r]},
             {"open_crack_segments", static_cast<int>(h.col("open_crack_segments")[r])},
             {"largest_aperture_m", h.col("largest_aperture_m")[r]},
             {"largest_aperture_top_face_m", h.col("largest_aperture_top_face_m")[r]},
             {"largest_aperture_bottom_face_m", h.col("largest_aperture_bottom_face_m")[r]},
             {"seal_ligament_m", h.col("seal_ligament_m")[r]},
             {"seal_ligament_grains", h.col("seal_ligament_m")[r] / flow_.grain()},
             {"k_eq_without_ligament_m_per_s",
              std::isfinite(h.col("k_eq_without_ligament_m_per_s")[r])
                  ? json(h.col("k_eq_without_ligament_m_per_s")[r])
                  : json(nullptr)}});
      }
    }
    out["barrier_at_frames"] = at_frames;
    if (!plate) {  // distortion = settlement / half the width of the settling base
      auto distortion = [&](const char* key) {
        return out.contains(key) && out[key].is_number() ? json(out[key].get<double>() / (0.5 * w))
                                                         : json(nullptr);
      };
      out["settlement_at_first_crack_m"] = out["first_crack_displacement_m"];
      out["distortion_at_first_crack"] = distortion("first_crack_displacement_m");
      out["distortion_at_through_crack"] = distortion("through_crack_displacement_m");
      out["distortion_at_loss_of_tightness"] = distortion("tightness_lost_displacement_m");
      out["final_distortion"] = distortion("final_displacement_m");
    }
    io::write_file_atomic(dir_.path("crack_segments.csv"),
                          flow_.segments_csv(final, cr.crack_of, q));
  }
  // the load curve (per millimetre of lift) and its plot, the paper's Figure 7, drawn from
  // the file as `claydem plot` redraws it
  {
    std::ostringstream c;
    c.precision(10);
    c << names.column << "," << names.load_column << "\n";
    for (size_t k = 0; k < curve_d_.size(); ++k) c << curve_d_[k] << "," << curve_load_[k] << "\n";
    io::write_file_atomic(dir_.path("load_curve.csv"), c.str());
  }
  draw_cap_cover_figures(dir_.path(""), out);
  // snapshot at the first crack: the first frame once the crack is confirmed
  if (crack_confirmed >= 0)
    for (const auto& [d, name] : frames_)
      if (d >= crack_confirmed) {
        std::error_code ec;  // a frame missing after a resume from a moved checkpoint
        std::filesystem::copy_file(dir_.path(name), dir_.path("first_crack.png"),
                                   std::filesystem::copy_options::overwrite_existing, ec);
        if (!ec) break;
      }
  // one-screen report, from the summary's figures
  text = cover_report_text(out, barrier_line);
  io::write_file_atomic(dir_.path("report.txt"), text);
  return out;
}

}  // namespace claydem::lab
