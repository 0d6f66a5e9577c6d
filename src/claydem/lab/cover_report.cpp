#include "claydem/lab/cover_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "claydem/lab/base_movement.h"

namespace claydem::lab {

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
}  // namespace

std::string cover_report_text(const json& s, const std::string& barrier_line) {
  std::ostringstream t;
  char line[240];
  const std::string mode = s.value("movement", std::string("plate"));
  const bool plate = mode == "plate" || mode == "heave";  // the base rises: the bursting test
  const double fc = num(s, "first_crack_displacement_m");
  const double final_load = num(s, "final_load_kPa"), final_disp = num(s, "final_displacement_m");
  const double w = num(s, "movement_width_m");
  if (plate) {
    const json& f = s.at("reference").at("field");
    const json& p = s.at("reference").at("paper_dem");
    const double f_crack = f.at("first_crack_m"), f_load = f.at("final_load_kPa"),
                 f_end = f.at("end_displacement_m");
    const double p_crack = p.at("first_crack_m"), p_load = p.at("final_load_kPa"),
                 p_end = p.at("end_displacement_m");
    t << (mode == "heave" ? "the base heaving along a profile, not a plate:\n" : "")
      << "claydem cap-cover bursting test                 claydem     paper (DEM)    field\n";
    if (std::isfinite(fc))
      std::snprintf(
          line, sizeof line,
          "first crack at plate displacement          %7.2f cm     %5.1f cm     %5.1f cm\n", cm(fc),
          cm(p_crack), cm(f_crack));
    else
      std::snprintf(
          line, sizeof line,
          "first crack at plate displacement             none     %5.1f cm     %5.1f cm\n",
          cm(p_crack), cm(f_crack));
    t << line;
    std::snprintf(
        line, sizeof line,
        "load at the end (%5.1f cm)                 %7.1f kPa   ~%4.0f kPa     %4.0f kPa\n",
        cm(final_disp), final_load, p_load, f_load);
    t << line;
    std::snprintf(
        line, sizeof line,
        "                                                        (at %2.0f cm)    (at %2.0f cm)\n",
        cm(p_end), cm(f_end));
    t << line;
    const double l19 = num(s, "load_at_19_cm_kPa");
    if (std::isfinite(l19)) {
      std::snprintf(line, sizeof line,
                    "load at 19 cm (the paper DEM's end)        %7.1f kPa   ~%4.0f kPa\n", l19,
                    p_load);
      t << line;
    }
  } else {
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
    row("first crack", "first_crack_displacement_m", "distortion_at_first_crack");
    row("a crack crosses the clay (link rule)", "through_crack_displacement_m",
        "distortion_at_through_crack");
    row("the barrier stops sealing", "tightness_lost_displacement_m",
        "distortion_at_loss_of_tightness");
    row("end of the run", "final_displacement_m", "final_distortion");
    std::snprintf(line, sizeof line,
                  "limiting distortion of compacted clay barriers (centrifuge)         %9.4f\n",
                  lim);
    t << line;
    std::snprintf(line, sizeof line,
                  "load on the settling base at the end       %7.1f kPa (at rest: %.1f kPa)\n",
                  final_load, num(s, "weight_load_kPa"));
    t << line;
  }
  std::snprintf(line, sizeof line,
                "max load                                   %7.1f kPa at %.1f cm\n",
                num(s, "max_load_kPa"), cm(num(s, "displacement_at_max_load_m")));
  t << line;
  if (plate) {
    std::snprintf(line, sizeof line, "weight of the layers on the plate          %7.1f kPa\n",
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
  // the barrier at each snapshot of frames/: its conductivity, its seal and the seal's margin
  if (s.contains("barrier_at_frames") && !s["barrier_at_frames"].empty()) {
    const double thr = num(s, "tightness_threshold_m_per_s");
    const MovementNames names = movement_names(s.value("movement", std::string("plate")));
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
  return t.str();
}

}  // namespace claydem::lab
