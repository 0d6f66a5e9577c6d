#include "claydem/field/cap_cover.h"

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
#include "claydem/analysis/curves.h"
#include "claydem/field/cover_report.h"
#include "claydem/io/output_dir.h"
#include "claydem/io/reference_curve.h"
#include "claydem/io/render_png.h"
#include "claydem/report/figures.h"
#include "claydem/scenario/base_movement.h"

namespace claydem::field {

namespace {
// The paper's figures (section "Application to a real case") and the field test (Camp 2008).
constexpr double kFieldFirstCrack_m = 0.02, kFieldFinalLoad_kPa = 42.0, kFieldEnd_m = 0.25;
constexpr double kPaperFirstCrack_m = 0.017, kPaperFinalLoad_kPa = 40.0, kPaperEnd_m = 0.19;
// Where x lies across a moving base of width w: in the axial part (|x| <= a quarter of the
// width), at an edge (within a quarter of the width of x = +-w/2), or beyond.
const char* place_across(double x, double w) {
  const double ax = std::abs(x);
  return ax <= 0.25 * w ? "axial" : ax <= 0.75 * w ? "edge" : "beyond";
}
// the limiting distortion (settlement / half the trough width) of compacted clay barriers in
// centrifuge tests (Rajesh & Viswanadham 2010)
constexpr double kCentrifugeDistortion = 0.07;
// The headline loads are the means of the load curve's millimetre samples over a window
// of this half-width (a noisy curve's single sample is not a figure), with their spread.
constexpr double kLoadHalfWindow_m = 0.005;
// first_crack.png's candidate states: at most this many, one per half millimetre
constexpr size_t kCandidates = 64;
constexpr double kCandidateSpacing_m = 0.0005;
}  // namespace

CapCoverReport::CapCoverReport(const scenario::CapCoverSpec& spec, const io::OutputDir& dir)
    : spec_(spec), dir_(dir) {
  if (spec_.frame_every > 0.0) std::filesystem::create_directories(dir_.path("frames"));
}

double CapCoverReport::displacement(const step::Simulation& sim) const {
  const double up = sim.walls[spec_.plate_wall].displacement.y - y0_plate_;
  return scenario::base_rises(spec_.movement) ? up : -up;  // settlement: downwards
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
  positions_by_id(sim, ref_x_, ref_y_);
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
  if (!crack_seen_ && sim.events.size() > events_seen_) take_first_crack_candidate(sim, d);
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
                  scenario::movement_names(spec_.movement).words, 100 * d, load_kPa(sim),
                  static_cast<long long>(sim.broken_tensile + sim.broken_shear));
    pending_.emplace_back(io::picture_of(sim, title), name);
    frames_.push_back({d, name});
    next_frame_ += spec_.frame_every;
    if (pending_.size() >= static_cast<size_t>(std::max(1, omp_get_max_threads()))) draw_frames();
  }
}

CapCoverReport::Layer CapCoverReport::clay_layer(const step::Simulation& sim) const {
  const auto& p = sim.particles;
  Layer l;
  double dsum = 0.0;
  int64_t n = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.material[i] != spec_.clay) continue;
    l.bottom = std::min(l.bottom, ref_y_[p.id[i]] - p.r[i]);
    l.top = std::max(l.top, ref_y_[p.id[i]] + p.r[i]);
    dsum += 2 * p.r[i];
    ++n;
  }
  l.dmean = n ? dsum / n : 0.0;
  return l;
}

std::vector<analysis::Failure> CapCoverReport::clay_failures(const step::Simulation& sim,
                                                             int64_t* sand) const {
  std::vector<analysis::Failure> f;
  if (sand) *sand = 0;
  for (size_t k = 0; k < sim.events.size(); ++k) {
    const auto& e = sim.events[k];
    if (sand && spec_.sand >= 0 && (e.material_i == spec_.sand || e.material_j == spec_.sand))
      ++*sand;
    if (e.material_i != spec_.clay || e.material_j != spec_.clay) continue;
    f.push_back({0.5 * (ref_x_[e.id_i] + ref_x_[e.id_j]), 0.5 * (ref_y_[e.id_i] + ref_y_[e.id_j]),
                 k < event_disp_.size() ? event_disp_[k] : 0.0,
                 e.mode == step::FailureMode::kTensile});
  }
  return f;
}

void CapCoverReport::take_first_crack_candidate(const step::Simulation& sim, double d) {
  bool clay = false;
  for (size_t k = events_seen_; k < sim.events.size(); ++k)
    clay =
        clay || (sim.events[k].material_i == spec_.clay && sim.events[k].material_j == spec_.clay);
  events_seen_ = sim.events.size();
  if (!clay || candidates_.size() >= kCandidates ||
      (!candidates_.empty() && d < candidates_.back().d + kCandidateSpacing_m))
    return;
  candidates_.push_back({d, load_kPa(sim), io::picture_of(sim, "")});
  const Layer l = clay_layer(sim);
  crack_seen_ = analysis::find_cracks(clay_failures(sim), spec_.crack_link_diameters * l.dmean,
                                      spec_.crack_min_bonds, l.bottom, l.top, l.dmean)
                    .first >= 0;
}

double CapCoverReport::draw_first_crack(const step::Simulation& sim, const analysis::Cracks& cr,
                                        const std::vector<analysis::Failure>& f,
                                        const std::vector<size_t>& event_of) {
  if (cr.first < 0) return -1.0;
  const scenario::MovementNames names = scenario::movement_names(spec_.movement);
  const analysis::Failure& first = f[cr.first];
  const Candidate* best = nullptr;
  for (const Candidate& c : candidates_)
    if (std::abs(c.d - first.disp) <= 0.001 &&
        (!best || std::abs(c.d - first.disp) < std::abs(best->d - first.disp)))
      best = &c;
  if (!best) {  // (a run resumed from a checkpoint taken meanwhile) the next frame
    for (const auto& [d, name] : frames_)
      if (d >= first.disp) {
        std::error_code ec;
        std::filesystem::copy_file(dir_.path(name), dir_.path("first_crack.png"),
                                   std::filesystem::copy_options::overwrite_existing, ec);
        if (!ec) return d;
      }
    return -1.0;
  }
  io::Picture pic = best->picture;
  // the ring: around the first crack's failures so far, where they broke (current positions)
  double sx = 0.0, sy = 0.0;
  int n = 0;
  std::vector<std::pair<double, double>> at;
  const int crack = cr.crack_of[cr.first];
  for (size_t k = 0; k < f.size(); ++k)
    if (cr.crack_of[k] == crack && f[k].disp <= best->d + 1e-12) {
      const auto& e = sim.events[event_of[k]];
      at.push_back({pic.px(e.x), pic.py(e.y)});
      sx += at.back().first;
      sy += at.back().second;
      ++n;
    }
  if (n == 0) {
    const auto& e = sim.events[event_of[cr.first]];
    at.push_back({pic.px(e.x), pic.py(e.y)});
    sx = at.back().first;
    sy = at.back().second;
    n = 1;
  }
  const double cx = sx / n, cy = sy / n;
  double r = 0.0;
  for (const auto& [x, y] : at) r = std::max(r, std::hypot(x - cx, y - cy));
  r += 3.0 * clay_layer(sim).dmean * pic.scale + 6.0;
  char label[160];
  std::snprintf(label, sizeof label, "first crack (%s), %s %.2f cm",
                first.tensile ? "tensile" : "shear", names.words, 100.0 * first.disp);
  pic.notes.push_back({cx, cy, r, label});
  char title[240];
  std::snprintf(title, sizeof title,
                "First crack: %s %.2f cm, load %.1f kN/m2 (the crack confirmed at %.2f cm, "
                "%lld bonds)",
                names.words, 100.0 * best->d, best->load, 100.0 * cr.first_confirmed,
                static_cast<long long>(spec_.crack_min_bonds));
  pic.title = title;
  io::draw_picture(pic, dir_.path("first_crack.png"));
  return best->d;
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

std::string CapCoverReport::progress(const run::StageView& v) const {
  if (!lifted_ || v.name != spec_.lift_stage) return {};
  char b[80];
  std::snprintf(b, sizeof b, "%s %.1f cm", scenario::movement_names(spec_.movement).words,
                100.0 * displacement(v.sim));
  return b;
}

void CapCoverReport::history_header(std::ostream& out) const {
  const scenario::MovementNames n = scenario::movement_names(spec_.movement);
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

// Shear damage at the end, by place across the moving base: the clay bonds that broke in
// shear, and those kept but sliding at their shear limit (yielded), at their pair's
// reference midpoint.
nlohmann::json CapCoverReport::shear_damage(const step::Simulation& sim,
                                            const std::vector<analysis::Failure>& f) const {
  using nlohmann::json;
  const auto& p = sim.particles;
  auto place = [&](double x) { return place_across(x, spec_.plate_width); };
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
  return {{"broken_in_shear", sh}, {"yielded_in_shear", yd}};
}

// The barrier's figures at the end and at each frame into `out`, crack_segments.csv; returns
// report.txt's lines of the barrier.
std::string CapCoverReport::barrier_figures(const step::Simulation& sim,
                                            const std::vector<int>& crack_of, nlohmann::json& out) {
  using nlohmann::json;
  const scenario::MovementNames names = scenario::movement_names(spec_.movement);
  const bool plate = scenario::base_rises(spec_.movement);
  const double w = spec_.plate_width;
  std::string barrier_line;
  if (!flow_.ready()) flow_.set_reference(sim, ref_x_, ref_y_);
  const BarrierTightness::Reading final = flow_.read(sim, true, true);
  const io::Table h = io::read_csv(dir_.path("history.csv"));
  const json b = flow_.summary(final, h, barrier_line);
  for (auto it = b.begin(); it != b.end(); ++it) out[it.key()] = it.value();
  const std::vector<double> q = flow_.segment_flows(final);
  out["crack_list"] = flow_.crack_list(final, crack_of, q);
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
  io::write_file_atomic(dir_.path("crack_segments.csv"), flow_.segments_csv(final, crack_of, q));
  return barrier_line;
}

// cracks.csv: every clay failure with its reference position and crack (-1: isolated).
void CapCoverReport::write_cracks_csv(const std::vector<analysis::Failure>& f,
                                      const std::vector<int>& crack_of) const {
  const scenario::MovementNames names = scenario::movement_names(spec_.movement);
  std::ostringstream c;
  c << "index,x_ref_m,y_ref_m," << names.column << ",mode,crack\n";
  c.precision(8);
  for (size_t k = 0; k < f.size(); ++k)
    c << k << "," << f[k].x << "," << f[k].y << "," << f[k].disp << ","
      << (f[k].tensile ? "tensile" : "shear") << "," << crack_of[k] << "\n";
  io::write_file_atomic(dir_.path("cracks.csv"), c.str());
}

// The headline loads: window means of the load curve with their spread; the weight.
nlohmann::json CapCoverReport::load_figures() const {
  using nlohmann::json;
  const double final_disp = curve_d_.back();
  const analysis::WindowMean final_load = analysis::window_mean(
      curve_d_, curve_load_, final_disp - 2.0 * kLoadHalfWindow_m, final_disp);
  const analysis::WindowMean max_load =
      analysis::largest_window_mean(curve_d_, curve_load_, kLoadHalfWindow_m);
  // like for like: the load at the paper DEM's end (19 cm), the window around it
  analysis::WindowMean load_19;
  if (final_disp >= kPaperEnd_m - 1e-9)
    load_19 = analysis::window_mean(curve_d_, curve_load_, kPaperEnd_m - kLoadHalfWindow_m,
                                    kPaperEnd_m + kLoadHalfWindow_m);
  return {{"load_at_19_cm_kPa", load_19.n ? json(load_19.mean) : json(nullptr)},
          {"load_at_19_cm_sd_kPa", load_19.n ? json(load_19.sd) : json(nullptr)},
          {"weight_load_kPa", weight_kPa_},
          {"final_load_kPa", final_load.mean},
          {"final_load_sd_kPa", final_load.sd},
          {"final_displacement_m", final_disp},
          {"max_load_kPa", max_load.mean},
          {"max_load_sd_kPa", max_load.sd},
          {"displacement_at_max_load_m", max_load.centre},
          {"load_window_half_width_m", kLoadHalfWindow_m}};
}

void CapCoverReport::finish(const step::Simulation& sim, run::RunEnd& end) {
  std::string text;
  const nlohmann::json cc = analyse(sim, text);
  end.report_text += text;
  nlohmann::json& summary = end.summary;
  for (auto it = cc.begin(); it != cc.end(); ++it) summary[it.key()] = it.value();
  for (const char* f : {"load_displacement.png", "leakage.png", "barrier_flow.png", "cracks.csv",
                        "crack_segments.csv", "load_curve.csv"})
    summary["files"].push_back(f);
  if (!summary["first_crack_picture_displacement_m"].is_null())
    summary["files"].push_back("first_crack.png");
}

nlohmann::json CapCoverReport::analyse(const step::Simulation& sim, std::string& text) {
  using nlohmann::json;
  draw_frames();
  json out;
  if (!lifted_) return out;
  const scenario::MovementNames names = scenario::movement_names(spec_.movement);
  const bool plate = scenario::base_rises(spec_.movement);  // the bursting test's figures
  const Layer layer = clay_layer(sim);
  const double bottom = layer.bottom, top = layer.top, dmean = layer.dmean;
  const double link = spec_.crack_link_diameters * dmean;
  // clay-clay failures in time order, at reference positions; the event of each
  int64_t in_sand = 0;
  const std::vector<analysis::Failure> f = clay_failures(sim, &in_sand);
  std::vector<size_t> event_of;
  for (size_t k = 0; k < sim.events.size(); ++k)
    if (sim.events[k].material_i == spec_.clay && sim.events[k].material_j == spec_.clay)
      event_of.push_back(k);
  int64_t tensile = 0, shear = 0;
  for (const auto& fk : f) (fk.tensile ? tensile : shear)++;
  const analysis::Cracks cr =
      analysis::find_cracks(f, link, spec_.crack_min_bonds, bottom, top, dmean);
  write_cracks_csv(f, cr.crack_of);
  const double crack_confirmed = cr.first_confirmed, through = cr.through, depth = cr.depth_ratio;
  const int ncracks = cr.count;
  const analysis::Failure* fc = cr.first >= 0 ? &f[cr.first] : nullptr;
  // where a crack lies across the plate: in the axial part (|x| <= a quarter of the plate
  // width), at an edge (within a quarter of the width of x = +-w/2), or beyond
  const double w = spec_.plate_width;
  auto place = [&](double x) { return place_across(x, w); };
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
      {"cracks_axial", n_axial},
      {"cracks_at_plate_edges", n_edge},
      {"cracks_beyond_plate", n_beyond},
      {"first_failure_displacement_m", f.empty() ? json(nullptr) : json(f[0].disp)},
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
  out.update(load_figures());
  out["shear_damage"] = shear_damage(sim, f);
  out["movement"] = names.mode;
  out["movement_width_m"] = w;
  if (!plate) {  // the paper's and the field's figures are the plate test's
    out.erase("load_at_19_cm_kPa");
    out.erase("load_at_19_cm_sd_kPa");
    out["reference"] = {{"centrifuge", {{"limiting_distortion", kCentrifugeDistortion}}}};
  }
  // the barrier's tightness at the end, and where it stopped sealing (history.csv's rows)
  const std::string barrier_line = barrier_figures(sim, cr.crack_of, out);
  // the load curve (per millimetre of lift) and its plot, the paper's Figure 7, drawn from
  // the file as `claydem plot` redraws it
  {
    std::ostringstream c;
    c.precision(10);
    c << names.column << "," << names.load_column << "\n";
    for (size_t k = 0; k < curve_d_.size(); ++k) c << curve_d_[k] << "," << curve_load_[k] << "\n";
    io::write_file_atomic(dir_.path("load_curve.csv"), c.str());
  }
  // the scenario's reference curves, beside the run's files (the figures are drawn from
  // the folder alone)
  out["reference_curves"] = json::array();
  for (size_t k = 0; k < spec_.reference_curves.size(); ++k) {
    const std::string name = "reference_curve_" + std::to_string(k + 1) + ".csv";
    io::write_file_atomic(dir_.path(name), io::reference_curve_csv(spec_.reference_curves[k]));
    out["reference_curves"].push_back({{"label", spec_.reference_curves[k].label},
                                       {"file", name},
                                       {"source", spec_.reference_curves[k].file}});
  }
  report::draw_cap_cover_figures(dir_.path(""), out);
  // snapshot at the first crack
  const double pictured = draw_first_crack(sim, cr, f, event_of);
  out["first_crack_picture_displacement_m"] = pictured >= 0.0 ? json(pictured) : json(nullptr);
  // one-screen report, from the summary's figures
  text = cover_report_text(out, barrier_line);
  return out;
}

}  // namespace claydem::field
