#include "claydem/report/figures.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "claydem/io/number_text.h"
#include "claydem/io/plot_png.h"
#include "claydem/io/render_png.h"
#include "claydem/io/table.h"
#include "claydem/report/report_html.h"
#include "claydem/run/run_checkpoint.h"
#include "claydem/scenario/base_movement.h"
#include "claydem/scenario/scenario.h"

namespace claydem::report {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Colour {
  double r, g, b;
};
constexpr Colour kPalette[] = {{0.10, 0.30, 0.80}, {0.85, 0.35, 0.10}, {0.10, 0.60, 0.20},
                               {0.60, 0.10, 0.60}, {0.20, 0.20, 0.20}, {0.80, 0.70, 0.10}};

io::Series series(std::string label, std::vector<double> x, std::vector<double> y, int k) {
  io::Series s{std::move(label), std::move(x), std::move(y)};
  const Colour c = kPalette[k % 6];
  s.r = c.r;
  s.g = c.g;
  s.b = c.b;
  return s;
}

using io::scaled;

double num(const json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number()) return std::nan("");
  return j[key].get<double>();
}

std::string path_in(const std::string& folder, const std::string& name) {
  return (fs::path(folder) / name).string();
}

struct Biax {
  double pressure, s1, s3;
  io::Table t;
};

// The biaxial series' figures: the deviator curves (Figure 4), the volumetric strains, the
// Mohr circles at failure with the Mohr-Coulomb envelope (Figure 5).
std::vector<std::pair<io::Plot, std::string>> biaxial_figures(const std::vector<Biax>& biax,
                                                              const json& summary) {
  io::Plot q{"Biaxial tests: deviator stress (Figure 4)",
             "axial strain (%)",
             "sigma1 - sigma3 (kPa)",
             {},
             {}};
  io::Plot v{"Biaxial tests: volumetric strain (compression > 0)",
             "axial strain (%)",
             "volumetric strain (%)",
             {},
             {}};
  io::Plot m{"Mohr circles at failure and Mohr-Coulomb envelope (Figure 5)",
             "normal stress (kPa)",
             "shear stress (kPa)",
             {},
             {}};
  m.equal_aspect = true;
  double smax = 0.0;
  int k = 0;
  for (const auto& b : biax) {
    const std::string label = "P = " + io::human(b.pressure) + " kPa";
    const auto ea = scaled(b.t.col("axial_strain"), 100);
    q.series.push_back(series(label, ea, b.t.col("deviator_kPa"), k));
    v.series.push_back(series(label, ea, scaled(b.t.col("volumetric_strain"), 100), k));
    const double cx = 0.5 * (b.s1 + b.s3), rr = 0.5 * (b.s1 - b.s3);
    std::vector<double> x, y;
    for (int a = 0; a <= 90; ++a) {
      const double th = std::numbers::pi * a / 90.0;
      x.push_back(cx + rr * std::cos(th));
      y.push_back(rr * std::sin(th));
    }
    m.series.push_back(series(label, x, y, k));
    smax = std::max(smax, b.s1);
    ++k;
  }
  const double phi = num(summary, "friction_angle_deg"), c = num(summary, "cohesion_kPa");
  if (std::isfinite(phi) && std::isfinite(c)) {
    const double t = std::tan(phi * std::numbers::pi / 180.0);
    m.series.push_back(
        series("tau = " + io::human(c) + " kPa + sigma tan " + io::human(phi) + " deg", {0.0, smax},
               {c, c + t * smax}, 4));
  }
  return {{q, "biaxial_curves.png"}, {v, "biaxial_volumetric.png"}, {m, "mohr.png"}};
}

}  // namespace

std::vector<std::string> draw_lab_figures(const std::string& folder, const json& summary) {
  std::vector<std::string> drawn;
  auto draw = [&](const io::Plot& p, const std::string& name) {
    io::plot_png(p, path_in(folder, name));
    drawn.push_back(name);
  };
  std::vector<Biax> biax;
  const io::Table* ucs = nullptr;
  const io::Table* ten = nullptr;
  std::vector<io::Table> tables;
  tables.reserve(summary.at("tests").size());
  for (const auto& test : summary.at("tests")) {
    const std::string f = test.at("folder"), kind = test.at("test");
    tables.push_back(io::read_csv(path_in(folder, f + "/history.csv")));
    const io::Table& t = tables.back();
    io::Plot plot;
    if (kind == "biaxial") {
      const double P = num(test, "confining_pressure_kPa");
      plot = {
          "Biaxial test, P = " + io::human(P) + " kPa", "axial strain (%)", "stress (kPa)", {}, {}};
      const auto ea = scaled(t.col("axial_strain"), 100);
      plot.series.push_back(
          series("deviator sigma1 - sigma3 (walls)", ea, t.col("deviator_kPa"), 0));
      plot.series.push_back(series("sigma1 (walls)", ea, t.col("sigma1_kPa"), 1));
      plot.series.push_back(
          series("sigma_yy (Love-Weber, interior)", ea, t.col("love_weber_syy_kPa"), 2));
      plot.series.push_back(series("sigma3 (walls)", ea, t.col("sigma3_kPa"), 3));
      biax.push_back(
          {P, num(test, "sigma1_at_failure_kPa"), num(test, "sigma3_at_failure_kPa"), t});
    } else if (kind == "unconfined") {
      plot = {"Unconfined compression", "axial strain (%)", "axial stress (kPa)", {}, {}};
      plot.series.push_back(
          series("axial stress", scaled(t.col("axial_strain"), 100), t.col("stress_kPa"), 0));
      plot.markers.push_back({"Rc = " + io::human(num(test, "peak_stress_kPa")) + " kPa",
                              100 * num(test, "strain_at_peak"), num(test, "peak_stress_kPa"),
                              false});
      ucs = &t;
    } else if (kind == "tension") {
      plot = {"Direct tension", "strain (%)", "tensile stress (kPa)", {}, {}};
      plot.series.push_back(
          series("tensile stress", scaled(t.col("strain"), 100), t.col("stress_kPa"), 0));
      plot.markers.push_back({"Rt = " + io::human(num(test, "tensile_strength_kPa")) + " kPa",
                              100 * num(test, "strain_at_peak"), num(test, "tensile_strength_kPa"),
                              false});
      ten = &t;
    } else if (kind == "brazilian") {
      plot = {"Brazilian splitting test",
              "platen approach / diameter (%)",
              "2F / (pi D) (kPa)",
              {},
              {}};
      plot.series.push_back(
          series("2F / (pi D)", scaled(t.col("strain"), 100), t.col("stress_kPa"), 0));
      plot.markers.push_back(
          {"Rt = " + io::human(num(test, "tensile_strength_kPa")) + " kPa (first crack)",
           100 * num(test, "strain_at_peak"), num(test, "tensile_strength_kPa"), false});
    } else {
      continue;
    }
    draw(plot, f + "/stress_strain.png");
  }
  if (!biax.empty())
    for (const auto& [p, name] : biaxial_figures(biax, summary)) draw(p, name);
  if (ucs && ten) {  // the paper's Figure 6: compression and tension on one plot
    io::Plot p{"Unconfined compression and direct tension (Figure 6)",
               "strain (%)",
               "stress (kPa), compression > 0",
               {},
               {}};
    p.series.push_back(series("unconfined compression", scaled(ucs->col("axial_strain"), 100),
                              ucs->col("stress_kPa"), 0));
    p.series.push_back(series("direct tension", scaled(ten->col("strain"), -100),
                              scaled(ten->col("stress_kPa"), -1), 1));
    draw(p, "compression_tension.png");
  }
  return drawn;
}

namespace {

// load_displacement.png (the paper's Figure 7): the load curve, the reference curves, the
// weight, the paper's and the field's marks (or the centrifuge's limit).
void draw_load_figure(const std::string& folder, const json& summary) {
  const io::Table t = io::read_csv(path_in(folder, "load_curve.csv"));
  const scenario::MovementNames names =
      scenario::movement_names(summary.value("movement", std::string("plate")));
  const std::string mode = names.mode;
  const bool plate = mode == "plate" || mode == "heave";  // the base rises
  io::Plot plot;
  plot.title = mode == "plate" ? "Cap-cover bursting test: plate load against plate displacement"
               : plate ? "Bursting test, the base heaving along a profile: load against lift"
                       : std::string("Cover over a settling ") + names.mode + ": " +
                             names.load_words + " against the settlement";
  plot.xlabel = std::string(names.words) + " (cm)";
  plot.ylabel = std::string(names.load_words) + " (kN/m2)";
  plot.series.push_back(
      series("claydem", scaled(t.col(names.column), 100), t.col(names.load_column), 0));
  // the scenario's reference curves (measured or published), dashed
  if (summary.contains("reference_curves"))
    for (size_t k = 0; k < summary["reference_curves"].size(); ++k) {
      const json& rc = summary["reference_curves"][k];
      const io::Table c = io::read_csv(path_in(folder, rc.at("file").get<std::string>()));
      io::Series s{rc.at("label").get<std::string>(), scaled(c.col("displacement_m"), 100),
                   c.col("load_kPa")};
      // colours apart from the paper's (grey), the field's (green) and claydem's (blue, red)
      static const double kColours[][3] = {
          {0.55, 0.2, 0.7}, {0.6, 0.4, 0.1}, {0.0, 0.55, 0.55}, {0.1, 0.1, 0.1}};
      s.r = kColours[k % 4][0];
      s.g = kColours[k % 4][1];
      s.b = kColours[k % 4][2];
      s.dashed = true;
      plot.series.push_back(s);
    }
  // the weight of the layers on the base before it moves
  if (std::isfinite(num(summary, "weight_load_kPa"))) {
    io::Marker wm{"weight of the layers " + io::human(num(summary, "weight_load_kPa")) + " kN/m2",
                  0.0,
                  num(summary, "weight_load_kPa"),
                  false,
                  0.35,
                  0.35,
                  0.35};
    wm.horizontal = true;
    plot.markers.push_back(wm);
  }
  const double fc = num(summary, "first_crack_displacement_m");
  if (!plate) {
    if (std::isfinite(fc))
      plot.markers.push_back({"claydem: first crack, distortion " +
                                  io::human(num(summary, "distortion_at_first_crack")),
                              100 * fc, 0, true, 0.85, 0.0, 0.0});
    const double lim = summary.at("reference").at("centrifuge").at("limiting_distortion");
    const double w = num(summary, "movement_width_m");
    plot.markers.push_back({"centrifuge: limiting distortion " + io::human(lim),
                            100 * lim * 0.5 * w, 0, true, 0.1, 0.6, 0.1});
  }
  if (plate) {
    const json& ref = summary.at("reference");
    const double field_crack = ref.at("field").at("first_crack_m"),
                 field_load = ref.at("field").at("final_load_kPa"),
                 field_end = ref.at("field").at("end_displacement_m");
    const double paper_crack = ref.at("paper_dem").at("first_crack_m"),
                 paper_load = ref.at("paper_dem").at("final_load_kPa"),
                 paper_end = ref.at("paper_dem").at("end_displacement_m");
    plot.markers.push_back({"field: first crack " + io::human(100 * field_crack) + " cm",
                            100 * field_crack, 0, true, 0.1, 0.6, 0.1});
    plot.markers.push_back({"paper DEM: first crack " + io::human(100 * paper_crack) + " cm",
                            100 * paper_crack, 0, true, 0.5, 0.5, 0.5});
    if (std::isfinite(fc))
      plot.markers.push_back({"claydem: first crack", 100 * fc, 0, true, 0.85, 0.0, 0.0});
    plot.markers.push_back(
        {"field: " + io::human(field_load) + " kN/m2 at " + io::human(100 * field_end) + " cm",
         100 * field_end, field_load, false, 0.1, 0.6, 0.1});
    plot.markers.push_back(
        {"paper DEM: ~" + io::human(paper_load) + " kN/m2 at " + io::human(100 * paper_end) + " cm",
         100 * paper_end, paper_load, false, 0.5, 0.5, 0.5});
    const double l19 = num(summary, "load_at_19_cm_kPa");
    if (std::isfinite(l19))
      plot.markers.push_back(
          {"claydem: " + io::human(l19) + " kN/m2 at 19 cm", 19.0, l19, false, 0.1, 0.3, 0.8});
  }
  io::plot_png(plot, path_in(folder, "load_displacement.png"));
}

// leakage.png: the barrier's equivalent conductivity during the movement (history.csv's rows
// of the moving stage) and without the seal's ligament; false when there is none to draw.
bool draw_leakage(const std::string& folder, const json& summary) {
  const scenario::MovementNames names =
      scenario::movement_names(summary.value("movement", std::string("plate")));
  const double fc = num(summary, "first_crack_displacement_m");
  // the barrier's equivalent conductivity during the lift (history.csv's rows of the lift)
  const io::Table h = io::read_csv(path_in(folder, "history.csv"));
  if (h.has("k_eq_m_per_s") && h.has("stage") && summary.contains("tightness_threshold_m_per_s")) {
    const auto& stage = h.text_col("stage");
    const std::string lift = summary.value("lift_stage", stage.empty() ? "" : stage.back());
    io::Series k = series("k_eq of the clay layer", {}, {}, 0);
    for (size_t r = 0; r < h.rows(); ++r)
      if (stage[r] == lift) {
        k.x.push_back(100 * h.col(names.column)[r]);
        k.y.push_back(h.col("k_eq_m_per_s")[r]);
      }
    // the margin: k_eq were the seal's ligament cracked as the network
    io::Series wo = series("k_eq were the seal's intact clay cracked", {}, {}, 3);
    wo.dashed = true;
    if (h.has("k_eq_without_ligament_m_per_s"))
      for (size_t r = 0; r < h.rows(); ++r)
        if (stage[r] == lift && std::isfinite(h.col("k_eq_without_ligament_m_per_s")[r])) {
          wo.x.push_back(100 * h.col(names.column)[r]);
          wo.y.push_back(h.col("k_eq_without_ligament_m_per_s")[r]);
        }
    if (!k.x.empty()) {
      io::Plot lk;
      lk.title = "Barrier tightness: equivalent vertical conductivity of the clay layer";
      lk.xlabel = std::string(names.words) + " (cm)";
      lk.ylabel = "k_eq (m/s), log scale";
      lk.log_y = true;
      const double thr = summary.at("tightness_threshold_m_per_s").get<double>(),
                   clay = num(summary, "clay_conductivity_m_per_s");
      lk.series.push_back(k);
      if (!wo.x.empty()) lk.series.push_back(wo);
      lk.series.push_back(
          series("threshold " + io::human(thr) + " m/s", {k.x.front(), k.x.back()}, {thr, thr}, 1));
      if (std::isfinite(clay))
        lk.series.push_back(series("intact clay " + io::human(clay) + " m/s",
                                   {k.x.front(), k.x.back()}, {clay, clay}, 2));
      if (std::isfinite(fc))
        lk.markers.push_back({"first crack", 100 * fc, 0, true, 0.85, 0.0, 0.0});
      const double lost = num(summary, "tightness_lost_displacement_m");
      if (std::isfinite(lost))
        lk.markers.push_back({"stops sealing", 100 * lost, 0, true, 0.1, 0.1, 0.6});
      io::plot_png(lk, path_in(folder, "leakage.png"));
      return true;
    }
  }
  return false;
}

// barrier_flow.png: the crack network in the reference layer, coloured by the flow along each
// segment; false when the folder has no crack_segments.csv.
bool draw_barrier_flow(const std::string& folder, const json& summary) {
  const scenario::MovementNames names =
      scenario::movement_names(summary.value("movement", std::string("plate")));
  // the crack network in the reference layer, coloured by the flow along each segment
  if (summary.contains("clay_layer_box_m") &&
      std::filesystem::exists(path_in(folder, "crack_segments.csv"))) {
    const io::Table c = io::read_csv(path_in(folder, "crack_segments.csv"));
    const auto& b = summary.at("clay_layer_box_m");
    const double bx0 = b[0], by0 = b[1], bx1 = b[2], by1 = b[3];
    io::Plot fp;
    // the layer's thickness drawn over 40 % of the plot's height, room above for the legend
    const int width = 1600, height = 620;
    const double thick = by1 - by0, span = 1.1 * (bx1 - bx0);
    fp.y_lo = by0 - 0.3 * thick;
    fp.y_hi = by0 + 2.2 * thick;
    const double exaggeration = (0.4 * (height - 120) / thick) / ((width - 255) / span);
    char title[200];
    std::snprintf(title, sizeof title,
                  "Crack network at the end, in the reference clay layer (heights x %.1f): "
                  "colour = flow along each segment for 1 m of head",
                  exaggeration);
    fp.title = title;
    fp.xlabel = "x (m)";
    fp.ylabel = "y (m)";
    io::Series box = series("clay layer", {bx0, bx1, bx1, bx0, bx0}, {by0, by0, by1, by1, by0}, 0);
    box.r = box.g = box.b = 0.3;
    box.width = 1.0;
    fp.series.push_back(box);
    // the moving base under the layer
    if (summary.contains("movement_width_m")) {
      const double w = summary.at("movement_width_m").get<double>(), y = by0 - 0.04 * (by1 - by0);
      io::Series base =
          series(std::string(names.mode) + " (" + io::human(w) + " m, under the layers)",
                 {-0.5 * w, 0.5 * w}, {y, y}, 0);
      base.r = base.g = base.b = 0.1;
      base.width = 6.0;
      fp.series.push_back(base);
    }
    // the colour scale: four decades down from the largest flow; less is drawn grey
    double qhi = -1e300;
    for (double q : c.col("flow_m3_per_s_per_m"))
      if (q > 0.0) qhi = std::max(qhi, std::log10(q));
    const double qlo = qhi - 4.0;
    bool low_listed = false, closed_listed = false, gap_listed = false;
    for (size_t k = 0; k < c.rows(); ++k) {
      const double x = c.col("x_ref_m")[k], y = c.col("y_ref_m")[k], tx = c.col("tx")[k],
                   ty = c.col("ty")[k], hl = 0.5 * c.col("length_m")[k],
                   q = c.col("flow_m3_per_s_per_m")[k], ap = c.col("aperture_m")[k];
      io::Series s{"", {x - hl * tx, x + hl * tx}, {y - hl * ty, y + hl * ty}};
      const bool interface = c.has("crack") && c.col("crack")[k] == -2;
      if (q > 0.0 && std::log10(q) >= qlo) {
        io::colour_of((std::log10(q) - qlo) / (qhi - qlo), s.r, s.g, s.b);
        s.width = 3.0;
        if (interface && !gap_listed) s.label = "gap under the clay (coloured by flow)";
        gap_listed = gap_listed || interface;
      } else if (ap > 0.0) {
        s.r = s.g = s.b = 0.6;
        if (!low_listed) s.label = "open, flow < 1e-4 of the largest";
        low_listed = true;
      } else {
        s.r = s.g = s.b = 0.85;
        s.width = 1.0;
        if (!closed_listed) s.label = "broken bond, closed again";
        closed_listed = true;
      }
      fp.series.push_back(s);
    }
    if (qhi > -1e300) fp.colour_bar = {"flow along the segment (m3/s per m)", qlo, qhi, true};
    // the seal's ligament: the intact clay along the path of least intact clay
    if (summary.contains("seal_ligament_stretches_m")) {
      bool first = true;
      for (const auto& st : summary.at("seal_ligament_stretches_m")) {
        io::Series l{first ? "seal: " + io::human(100.0 * num(summary, "seal_ligament_m")) +
                                 " cm of intact clay (" +
                                 io::human(num(summary, "seal_ligament_grains")) + " grains)"
                           : "",
                     {st[0].get<double>(), st[2].get<double>()},
                     {st[1].get<double>(), st[3].get<double>()}};
        l.r = l.g = l.b = 0.0;
        l.width = 3.0;
        l.dashed = true;
        fp.series.push_back(l);
        first = false;
      }
    }
    io::plot_png(fp, path_in(folder, "barrier_flow.png"), width, height);
    return true;
  }
  return false;
}

}  // namespace

std::vector<std::string> draw_cap_cover_figures(const std::string& folder, const json& summary) {
  draw_load_figure(folder, summary);
  std::vector<std::string> drawn = {"load_displacement.png"};
  if (draw_leakage(folder, summary)) drawn.push_back("leakage.png");
  if (draw_barrier_flow(folder, summary)) drawn.push_back("barrier_flow.png");
  return drawn;
}

std::string final_picture_title(const std::string& title, const step::Simulation& sim,
                                const json& summary) {
  const std::string bonds = std::to_string(sim.broken_tensile + sim.broken_shear) + " broken bonds";
  if (!summary.contains("final_displacement_m") || !summary.contains("movement"))
    return title + "  (t = " + io::human(sim.time) + " s, " + bonds + ")";
  // a moving base: where it ended, and the load on it
  const scenario::MovementNames names =
      scenario::movement_names(summary["movement"].get<std::string>());
  char b[160];
  std::snprintf(b, sizeof b, ": %s %.1f cm, load %.1f kN/m2, %s", names.words,
                100.0 * num(summary, "final_displacement_m"), num(summary, "final_load_kPa"),
                bonds.c_str());
  return title + b;
}

std::vector<std::string> redraw(const std::string& folder) {
  const std::string sp = path_in(folder, "summary.json");
  std::ifstream in(sp);
  if (!in) throw scenario::InputError("cannot open " + sp + ": not a claydem results folder");
  json summary;
  try {
    summary = json::parse(in);
  } catch (const json::exception& e) {
    throw scenario::InputError(sp + ": not valid JSON: " + e.what());
  }
  std::vector<std::string> drawn;
  try {
    if (summary.contains("tests")) return draw_lab_figures(folder, summary);
    if (summary.contains("reference") && fs::exists(path_in(folder, "load_curve.csv")))
      drawn = draw_cap_cover_figures(folder, summary);
  } catch (const json::exception& e) {
    throw scenario::InputError(sp + ": not a summary claydem wrote (" + e.what() + ")");
  }
  const std::string ck = path_in(folder, "checkpoint.bin");
  if (fs::exists(ck)) {
    const step::Simulation sim = run::checkpoint_model(ck);
    const std::string title = summary.value("title", std::string()).empty()
                                  ? summary.value("scenario", std::string())
                                  : summary.value("title", std::string());
    io::render_png(sim, path_in(folder, "final.png"), final_picture_title(title, sim, summary));
    drawn.push_back("final.png");
  }
  write_report_html(folder, summary, "",
                    !summary.contains("calibration") && !summary.contains("study_file"));
  drawn.push_back("report.html");
  return drawn;
}

}  // namespace claydem::report
