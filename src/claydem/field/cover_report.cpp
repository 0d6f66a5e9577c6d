#include "claydem/field/cover_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "claydem/scenario/base_movement.h"

namespace claydem::field {

namespace {
using nlohmann::json;

double num(const json& s, const char* key) {
  return s.contains(key) && s[key].is_number() ? s[key].get<double>() : NAN;
}
std::string text(const json& s, const char* key) {
  return s.contains(key) && s[key].is_string() ? s[key].get<std::string>() : "-";
}
double cm(double m) {
  return 100.0 * m;
}
// "49.1 +- 2.3" from a headline load and its window's spread (key, key's _sd twin)
std::string load_text(const json& s, const char* key) {
  const std::string k = key;  // "..._kPa" -> "..._sd_kPa"
  const std::string sd_key = k.substr(0, k.size() - 4) + "_sd_kPa";
  char b[48];
  const double v = num(s, key), sd = num(s, sd_key.c_str());
  if (std::isfinite(sd))
    std::snprintf(b, sizeof b, "%.1f +- %.1f", v, sd);
  else
    std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}
// The bursting test's table: claydem against the paper's DEM and the field.
void plate_table(std::ostringstream& t, const json& s) {
  char line[240];
  const std::string mode = s.value("movement", std::string("plate"));
  const double fc = num(s, "first_crack_displacement_m");
  const double final_disp = num(s, "final_displacement_m");
  const json& f = s.at("reference").at("field");
  const json& p = s.at("reference").at("paper_dem");
  const double f_crack = f.at("first_crack_m"), f_load = f.at("final_load_kPa"),
               f_end = f.at("end_displacement_m");
  const double p_crack = p.at("first_crack_m"), p_load = p.at("final_load_kPa"),
               p_end = p.at("end_displacement_m");
  t << (mode == "heave" ? "the base heaving along a profile, not a plate:\n" : "");
  // the table's columns: what, claydem, the paper's DEM, the field
  auto row = [&](const std::string& what, const std::string& ours, const std::string& paper,
                 const std::string& field) {
    std::snprintf(line, sizeof line, "%-44s %-22s %-13s %s\n", what.c_str(), ours.c_str(),
                  paper.c_str(), field.c_str());
    t << line;
  };
  auto fmt = [](const char* f, double v) {
    char b[48];
    std::snprintf(b, sizeof b, f, v);
    return std::string(b);
  };
  row("claydem cap-cover bursting test", "claydem", "paper (DEM)", "field");
  row("first crack at plate displacement", std::isfinite(fc) ? fmt("%.2f cm", cm(fc)) : "none",
      fmt("%.1f cm", cm(p_crack)), fmt("%.1f cm", cm(f_crack)));
  char what[64];
  std::snprintf(what, sizeof what, "load at the end (mean over %.1f-%.1f cm)", cm(final_disp) - 1.0,
                cm(final_disp));
  row(what, load_text(s, "final_load_kPa") + " kN/m2", fmt("~%.0f kN/m2", p_load),
      fmt("%.0f kN/m2", f_load));
  row("", "", fmt("(at %.0f cm)", cm(p_end)), fmt("(at %.0f cm)", cm(f_end)));
  if (std::isfinite(num(s, "load_at_19_cm_kPa")))
    row("load at 19 cm (mean over 18.5-19.5 cm)", load_text(s, "load_at_19_cm_kPa") + " kN/m2",
        fmt("~%.0f kN/m2", p_load), "");
}

// A settling base's table: the settlement and distortion of each event against the
// centrifuge tests' limiting distortion.
void settling_table(std::ostringstream& t, const json& s) {
  char line[240];
  const std::string mode = s.value("movement", std::string("plate"));
  const double w = num(s, "movement_width_m");
  const double lim = s.at("reference").at("centrifuge").at("limiting_distortion");
  std::snprintf(line, sizeof line,
                "claydem cover over a settling %s, %.2f m wide     settlement   distortion\n",
                mode.c_str(), w);
  t << line;
  auto row = [&](const char* what, const char* key, const char* dkey) {
    const double d = num(s, key), q = num(s, dkey);
    if (std::isfinite(d))
      std::snprintf(line, sizeof line, "%-40s %8.2f cm   %9.4f\n", what, cm(d), q);
    else
      std::snprintf(line, sizeof line, "%-40s     none\n", what);
    t << line;
  };
  for (const scenario::MovementEvent& e : scenario::kMovementEvents)
    row(e.words, e.displacement_key, e.distortion_key);
  std::snprintf(line, sizeof line,
                "limiting distortion of compacted clay barriers (centrifuge)         %9.4f\n", lim);
  t << line;
  std::snprintf(
      line, sizeof line,
      "load on the settling base, mean over its last cm: %s kN/m2 (at rest: %.1f kN/m2)\n",
      load_text(s, "final_load_kPa").c_str(), num(s, "weight_load_kPa"));
  t << line;
}

// The barrier at each snapshot of frames/: its conductivity, its seal and the seal's margin.
void barrier_at_frames(std::ostringstream& t, const json& s) {
  char line[240];
  if (s.contains("barrier_at_frames") && !s["barrier_at_frames"].empty()) {
    const double thr = num(s, "tightness_threshold_m_per_s");
    const scenario::MovementNames names =
        scenario::movement_names(s.value("movement", std::string("plate")));
    const char* column = names.column;
    t << "the barrier at each frame (" << names.words
      << ", k_eq, the seal's intact clay, k_eq without it / threshold):\n";
    for (const json& f : s["barrier_at_frames"]) {
      const double d = num(f, column);
      const double wo = num(f, "k_eq_without_ligament_m_per_s");
      char w[40] = "  -";
      if (std::isfinite(wo)) std::snprintf(w, sizeof w, "%6.2f", wo / thr);
      std::snprintf(line, sizeof line, "  %6.1f cm  %9.3g m/s  %6.1f cm (%5.1f grains)  %s\n",
                    cm(d), num(f, "k_eq_m_per_s"), cm(num(f, "seal_ligament_m")),
                    num(f, "seal_ligament_grains"), w);
      t << line;
    }
  }
}

}  // namespace

std::string cover_report_text(const json& s, const std::string& barrier_line) {
  std::ostringstream t;
  char line[240];
  const std::string mode = s.value("movement", std::string("plate"));
  const bool plate = mode == "plate" || mode == "heave";  // the base rises: the bursting test
  const double fc = num(s, "first_crack_displacement_m");
  const double w = num(s, "movement_width_m");
  if (plate)
    plate_table(t, s);
  else
    settling_table(t, s);
  std::snprintf(line, sizeof line,
                "max load (the largest mean over 1 cm)        %s kN/m2 at %.1f cm\n",
                load_text(s, "max_load_kPa").c_str(), cm(num(s, "displacement_at_max_load_m")));
  t << line;
  if (plate) {
    std::snprintf(line, sizeof line, "weight of the layers on the plate            %.1f kN/m2\n",
                  num(s, "weight_load_kPa"));
    t << line;
  }
  const double x = num(s, "first_crack_x_m");
  std::snprintf(line, sizeof line,
                "first crack: %s at x = %.2f m; %d crack(s), deepest %.0f%% of the clay\n",
                text(s, "first_crack_mode").c_str(), std::isfinite(x) ? x : 0.0,
                s.value("cracks", 0), 100 * num(s, "crack_depth_ratio"));
  t << line;
  if (std::isfinite(fc)) {
    if (plate)
      std::snprintf(line, sizeof line,
                    "first crack in the %s part (plate |x| <= %.2f m is axial), from the %s face; "
                    "the field's opened in the axial part\n",
                    text(s, "first_crack_place").c_str(), 0.25 * w,
                    text(s, "first_crack_face").c_str());
    else
      std::snprintf(line, sizeof line,
                    "first crack in the %s part (|x| <= %.2f m is axial, up to %.2f m the edge), "
                    "from the %s face\n",
                    text(s, "first_crack_place").c_str(), 0.25 * w, 0.75 * w,
                    text(s, "first_crack_face").c_str());
    t << line;
  }
  std::snprintf(line, sizeof line, "cracks at the end: %d axial, %d at the %s edges, %d beyond\n",
                s.value("cracks_axial", 0), s.value("cracks_at_plate_edges", 0),
                plate ? "plate" : mode.c_str(), s.value("cracks_beyond_plate", 0));
  t << line;
  if (plate) {
    const double th = num(s, "through_crack_displacement_m");
    if (std::isfinite(th))
      std::snprintf(line, sizeof line,
                    "a crack crosses the whole clay layer (link rule) at %7.2f cm\n", cm(th));
    else
      std::snprintf(line, sizeof line, "no crack crosses the whole clay layer (link rule)\n");
    t << line;
  }
  t << barrier_line;
  std::snprintf(line, sizeof line,
                "broken bonds in the clay: %lld tensile, %lld shear; in the %s: %lld\n",
                s.value("broken_bonds_tensile", 0LL), s.value("broken_bonds_shear", 0LL),
                plate ? "sand" : "layer below", s.value("broken_bonds_in_sand", 0LL));
  t << line;
  std::snprintf(line, sizeof line,
                "bonds kept but sliding at their shear limit (shear damage): %lld\n",
                s.value("bonds_yielded_in_shear", 0LL));
  t << line;
  if (s.contains("shear_damage")) {
    const json& b = s["shear_damage"]["broken_in_shear"];
    const json& y = s["shear_damage"]["yielded_in_shear"];
    std::snprintf(line, sizeof line,
                  "clay bonds broken / yielded in shear: %d / %d axial, %d / %d at the edges, "
                  "%d / %d beyond\n",
                  b.value("axial", 0), y.value("axial", 0), b.value("edge", 0), y.value("edge", 0),
                  b.value("beyond", 0), y.value("beyond", 0));
    t << line;
  }
  barrier_at_frames(t, s);
  return t.str();
}

}  // namespace claydem::field
