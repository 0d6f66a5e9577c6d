// claydem::field::BarrierTightness's outputs: the crack list, crack_segments.csv, the seal
// and its verdict, summary.json's keys and report.txt's lines (field/barrier_tightness.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "claydem/field/barrier_tightness.h"
#include "claydem/io/number_text.h"
#include "claydem/scenario/base_movement.h"

namespace claydem::field {

std::vector<int> BarrierTightness::segment_cracks(const Reading& r,
                                                  const std::vector<int>& crack_of) const {
  std::vector<int> of(r.segments.size(), -1);
  for (size_t k = 0; k < of.size(); ++k) {
    const int32_t f = r.failure[k];
    if (f >= 0 && static_cast<size_t>(f) < crack_of.size()) of[k] = crack_of[f];
  }
  return of;
}

nlohmann::json BarrierTightness::crack_list(const Reading& r, const std::vector<int>& crack_of,
                                            const std::vector<double>& q) const {
  nlohmann::json out = nlohmann::json::array();
  const std::vector<int> of = segment_cracks(r, crack_of);
  std::vector<int> ids;
  for (int c : of)
    if (c >= 0 && std::find(ids.begin(), ids.end(), c) == ids.end()) ids.push_back(c);
  for (int c : ids) {
    int bonds = 0, open = 0;
    double length = 0.0, al = 0.0, amax = 0.0, ahmax = 0.0, s2 = 0.0, c2 = 0.0, flow = 0.0, x = 0.0;
    double y0 = 1e300, y1 = -1e300;
    for (size_t k = 0; k < r.segments.size(); ++k) {
      if (of[k] != c) continue;
      const auto& s = r.segments[k];
      ++bonds;
      const double gap = r.gap[k];
      open += gap > 0.0;
      length += s.length;
      al += gap * s.length;
      amax = std::max(amax, gap);
      ahmax = std::max(ahmax, s.aperture);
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
                   {"largest_hydraulic_aperture_m", ahmax},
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
  const std::vector<int> of = segment_cracks(r, crack_of);
  c << "x_ref_m,y_ref_m,tx,ty,length_m,aperture_m,hydraulic_aperture_m,flow_m3_per_s_per_m,"
       "crack\n";
  for (size_t k = 0; k < r.segments.size(); ++k) {
    const auto& s = r.segments[k];
    c << s.x << "," << s.y << "," << s.tx << "," << s.ty << "," << s.length << "," << r.gap[k]
      << "," << s.aperture << "," << q[k] << "," << of[k] << "\n";
  }
  // the channels along the barrier's bottom face where it came off the layer under it
  for (size_t k = 0; k < r.interface.size(); ++k) {
    const auto& s = r.interface[k];
    const double flow = k + r.segments.size() < q.size() ? q[k + r.segments.size()] : 0.0;
    c << s.x << "," << s.y << "," << s.tx << "," << s.ty << "," << s.length << "," << s.aperture
      << "," << spec_.aperture(s.aperture, 0.0) << "," << flow << ",-2\n";
  }
  return c.str();
}

namespace {
std::string verdict_of(double k_eq, double threshold, double ligament, double min_ligament) {
  if (k_eq > threshold) return "not sealing";
  return ligament < min_ligament ? "limited by resolution" : "sealing";
}
}  // namespace

nlohmann::json BarrierTightness::seal_json(const Reading& r) const {
  using nlohmann::json;
  const auto& s = r.seal;
  json st = json::array();
  for (const auto& t : s.stretches) st.push_back({t.x0, t.y0, t.x1, t.y1});
  return {{"seal_ligament_m", s.length_m},
          {"seal_ligament_grains", dmean_ > 0.0 ? s.length_m / dmean_ : 0.0},
          {"seal_ligament_stretches_m", st},
          {"k_eq_without_ligament_m_per_s",
           s.k_eq_without >= 0.0 ? json(s.k_eq_without) : json(nullptr)},
          {"verdict", verdict_of(r.flow.k_eq, spec_.tightness_threshold, s.length_m,
                                 spec_.seal_min_grains * dmean_)}};
}

// report.txt's lines of the barrier: k_eq against the threshold, where it stopped sealing,
// the seal's ligament and its longest stretch, k_eq without it, the resolution's limit.
std::string BarrierTightness::report_lines(const Reading& final, double lost, double end,
                                           const std::string& verdict) const {
  const double H = grid_.y1 - grid_.y0;
  const double thr = spec_.tightness_threshold, k = final.flow.k_eq;
  const auto& lig = final.seal;
  std::ostringstream t;
  char line[512];
  std::snprintf(line, sizeof line,
                "barrier: k_eq %.3g m/s at the end (intact clay %.3g, threshold %.3g, %.3g x "
                "%s it): ",
                k, spec_.clay_conductivity, thr, k > thr ? k / thr : thr / k,
                k > thr ? "above" : "below");
  t << line;
  if (lost >= 0.0)
    std::snprintf(line, sizeof line, "it stopped sealing at %.2f cm\n", 100.0 * lost);
  else if (verdict == "limited by resolution")
    std::snprintf(line, sizeof line, "below the threshold at %.1f cm, but see the seal\n",
                  100.0 * end);
  else
    std::snprintf(line, sizeof line, "still sealing at %.1f cm\n", 100.0 * end);
  t << line;
  if (lig.cracked_through) {
    t << "  seal: a crack network crosses the clay; only its hydraulic aperture ("
      << io::human(lig.aperture_m * 1e6) << " micrometres at most) limits the leak\n";
  } else if (lig.stretches.empty()) {
    t << "  seal: no crack is open; the whole layer (" << io::human(100.0 * H) << " cm) holds\n";
  } else {
    const auto& a =
        *std::max_element(lig.stretches.begin(), lig.stretches.end(),
                          [](const auto& p, const auto& q) { return p.length() < q.length(); });
    std::snprintf(line, sizeof line,
                  "  seal: it rests on %.1f cm of intact clay (%.1f grains of %.1f mm) along the "
                  "path of least intact clay, in %zu stretch(es); the longest, %.1f cm, at x = "
                  "%.2f m, from %.1f to %.1f cm above the clay's bottom face",
                  100.0 * lig.length_m, lig.length_m / dmean_, 1e3 * dmean_, lig.stretches.size(),
                  100.0 * a.length(), 0.5 * (a.x0 + a.x1), 100.0 * (a.y0 - grid_.y0),
                  100.0 * (a.y1 - grid_.y0));
    t << line;
    if (lig.length_m >= kLigamentSearchGrains * dmean_)
      t << "; an upper bound: gaps of more than " << io::human(kLigamentSearchGrains)
        << " grains between two cracks are not looked across";
    t << "\n";
    if (lig.k_eq_without >= 0.0) {
      std::snprintf(line, sizeof line,
                    "  without it (cracked as the network, %.3g micrometres) k_eq would be %.3g "
                    "m/s, %.3g x the threshold\n",
                    lig.aperture_m * 1e6, lig.k_eq_without, lig.k_eq_without / thr);
      t << line;
    }
    if (verdict == "limited by resolution") {
      std::snprintf(line, sizeof line,
                    "  the verdict is limited by the model's resolution: the seal rests on fewer "
                    "than %.3g grains, so the model cannot say that the barrier seals\n",
                    spec_.seal_min_grains);
      t << line;
    }
  }
  return t.str();
}

// k_eq at the end and the verdict under other aperture laws: as set, caps of 1 mm, 10 and
// 100 micrometres, closure at 100 kPa.
nlohmann::json BarrierTightness::aperture_law_sensitivity(const Reading& final) const {
  using nlohmann::json;
  const double thr = spec_.tightness_threshold, k = final.flow.k_eq;
  const auto& lig = final.seal;
  json laws = json::array();
  const analysis::HydraulicApertureLaw base = spec_.aperture;
  const std::pair<const char*, analysis::HydraulicApertureLaw> variants[] = {
      {"as set", base},
      {"cap 1 mm", {base.ratio, 1e-3, base.closure_stress_Pa}},
      {"cap 10 micrometres", {base.ratio, 10e-6, base.closure_stress_Pa}},
      {"cap 100 micrometres", {base.ratio, 100e-6, base.closure_stress_Pa}},
      {"closure 100 kPa", {base.ratio, base.max_m, 1e5}}};
  for (const auto& [name, law] : variants) {
    // (the law as set: the reading's own flow, not solved again)
    const double kl = &law == &variants[0].second ? k : k_eq_with(final, law);
    laws.push_back(
        {{"law", name},
         {"ratio", law.ratio},
         {"max_m", law.max_m},
         {"closure_stress_kPa", 1e-3 * law.closure_stress_Pa},
         {"k_eq_final_m_per_s", kl},
         {"verdict", verdict_of(kl, thr, lig.length_m, spec_.seal_min_grains * dmean_)}});
  }
  return laws;
}

nlohmann::json BarrierTightness::summary(const Reading& final, const io::Table& history,
                                         std::string& report_line) const {
  using nlohmann::json;
  // the first history row of the lift at which k_eq passed the threshold
  double lost = -1.0, end = 0.0;
  const char* column = scenario::movement_names(spec_.movement).column;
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
  const double thr = spec_.tightness_threshold, k = final.flow.k_eq;
  const json seal = seal_json(final);
  const std::string verdict = seal["verdict"];
  report_line = report_lines(final, lost, end, verdict);
  const analysis::HydraulicApertureLaw base = spec_.aperture;
  const json laws = aperture_law_sensitivity(final);
  json out = {
      {"lift_stage", spec_.lift_stage},
      {"clay_conductivity_m_per_s", spec_.clay_conductivity},
      {"below_conductivity_m_per_s",
       options_.below.thickness_m > 0.0 ? json(options_.below.conductivity) : json(nullptr)},
      {"below_thickness_m", options_.below.thickness_m},
      {"equivalent_conductivity_final_m_per_s", k},
      {"tightness_margin", thr / k},
      // per unit hydraulic gradient across the layer: k_eq W, and the part over the plate
      {"leakage_final_m3_per_s_per_m", k * W},
      {"leakage_over_plate_final_m3_per_s_per_m", final.flow.q_window * H},
      {"tightness_threshold_m_per_s", thr},
      {"tightness_lost_displacement_m", lost >= 0.0 ? json(lost) : json(nullptr)},
      {"open_crack_segments", final.open},
      {"opened_unbonded_faces", final.opened_unbonded},
      {"crack_segments", final.segments.size()},
      {"broken_clay_bonds_as_segments",
       std::count_if(final.failure.begin(), final.failure.end(), [](int32_t f) { return f >= 0; })},
      {"largest_aperture_m", final.max_aperture},
      {"largest_aperture_top_face_m", final.max_aperture_top},
      {"largest_aperture_bottom_face_m", final.max_aperture_bottom},
      {"largest_hydraulic_aperture_m", final.max_hydraulic_aperture},
      {"hydraulic_aperture_law",
       {{"ratio", base.ratio},
        {"max_m", base.max_m},
        {"closure_stress_kPa", 1e-3 * base.closure_stress_Pa}}},
      {"interface_channels", final.interface_channels},
      {"largest_interface_gap_m", final.max_interface_gap},
      {"aperture_law_sensitivity", laws},
      {"flow_grid_cells", {grid_.nx, grid_.ny}},
      {"clay_layer_box_m", {grid_.x0, grid_.y0, grid_.x1, grid_.y1}}};
  for (auto it = seal.begin(); it != seal.end(); ++it) out[it.key()] = it.value();
  return out;
}

}  // namespace claydem::field
