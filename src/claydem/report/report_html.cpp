#include "claydem/report/report_html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "claydem/io/output_dir.h"
#include "claydem/scenario/base_movement.h"

namespace claydem::report {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  return o;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

double num(const json& s, const char* key) {
  return s.contains(key) && s[key].is_number() ? s[key].get<double>() : NAN;
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// a headline load: "49.1 &plusmn; 2.3 kN/m2" from KEY_kPa and KEY_sd_kPa
std::string load(const json& s, const std::string& key) {
  const std::string sd = key.substr(0, key.size() - 4) + "_sd_kPa";
  const double v = num(s, key.c_str()), e = num(s, sd.c_str());
  if (!std::isfinite(v)) return "-";
  return fixed(v, 1) + (std::isfinite(e) ? " &plusmn; " + fixed(e, 1) : std::string()) + " kN/m2";
}

std::string cm(const json& s, const char* key) {
  const double v = num(s, key);
  return std::isfinite(v) ? fixed(100.0 * v, 2) + " cm" : "none";
}

struct Table {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // cells already HTML
};

void put(std::ostringstream& o, const Table& t) {
  o << "<table>\n<caption>" << escape(t.caption) << "</caption>\n";
  if (std::any_of(t.header.begin(), t.header.end(),
                  [](const std::string& h) { return !h.empty(); })) {
    o << "<tr>";
    for (const auto& h : t.header) o << "<th>" << escape(h) << "</th>";
    o << "</tr>\n";
  }
  for (const auto& r : t.rows) {
    o << "<tr>";
    for (const auto& c : r) o << "<td>" << c << "</td>";
    o << "</tr>\n";
  }
  o << "</table>\n";
}

// The cap cover's figures against the paper and the field, or the centrifuge tests.
std::vector<Table> cover_tables(const json& s) {
  std::vector<Table> out;
  const std::string mode = s.value("movement", std::string("plate"));
  const json& ref = s.at("reference");
  if (ref.contains("field")) {
    const json& f = ref.at("field");
    const json& p = ref.at("paper_dem");
    Table t{
        "The bursting test against the paper's DEM and the field test (loads: the mean over "
        "a window of the load curve, with its standard deviation)",
        {"figure", "claydem", "paper (DEM)", "field"},
        {}};
    t.rows.push_back({"first crack at plate displacement", cm(s, "first_crack_displacement_m"),
                      fixed(100.0 * p.value("first_crack_m", NAN), 1) + " cm",
                      fixed(100.0 * f.value("first_crack_m", NAN), 1) + " cm"});
    const double end = num(s, "final_displacement_m");
    t.rows.push_back({"load at the end (" + fixed(100.0 * end - 1.0, 1) + " to " +
                          fixed(100.0 * end, 1) + " cm)",
                      load(s, "final_load_kPa"),
                      "~" + fixed(p.value("final_load_kPa", NAN), 0) + " kN/m2 at " +
                          fixed(100.0 * p.value("end_displacement_m", NAN), 0) + " cm",
                      fixed(f.value("final_load_kPa", NAN), 0) + " kN/m2 at " +
                          fixed(100.0 * f.value("end_displacement_m", NAN), 0) + " cm"});
    if (s.contains("load_at_19_cm_kPa") && s["load_at_19_cm_kPa"].is_number())
      t.rows.push_back({"load at 19 cm (18.5 to 19.5 cm)", load(s, "load_at_19_cm_kPa"),
                        "~" + fixed(p.value("final_load_kPa", NAN), 0) + " kN/m2", ""});
    t.rows.push_back({"largest load (1 cm window)",
                      load(s, "max_load_kPa") + " at " + cm(s, "displacement_at_max_load_m"), "",
                      ""});
    t.rows.push_back({"weight of the layers on the plate",
                      fixed(num(s, "weight_load_kPa"), 1) + " kN/m2", "", ""});
    t.rows.push_back({"where the first crack opened",
                      escape(s.value("first_crack_place", std::string("-"))) + ", from the " +
                          escape(s.value("first_crack_face", std::string("-"))) + " face",
                      "axial part", "axial part"});
    out.push_back(t);
  } else if (ref.contains("centrifuge")) {
    const double lim = ref.at("centrifuge").value("limiting_distortion", NAN);
    Table t{"The cover over a settling " + mode +
                " against the limiting distortion of compacted clay barriers in centrifuge "
                "tests (" +
                fixed(lim, 3) + ")",
            {"event", "settlement", "distortion", "against the limit"},
            {}};
    auto row = [&](const char* what, const char* key, const char* dkey) {
      const double q = num(s, dkey);
      t.rows.push_back({what, cm(s, key), fixed(q, 4),
                        std::isfinite(q) ? fixed(q / lim, 2) + " x the limit" : ""});
    };
    for (const scenario::MovementEvent& e : scenario::kMovementEvents)
      row(e.words, e.displacement_key, e.distortion_key);
    t.rows.push_back({"load on the settling base at the end", load(s, "final_load_kPa"),
                      "at rest " + fixed(num(s, "weight_load_kPa"), 1) + " kN/m2", ""});
    out.push_back(t);
  }
  if (s.contains("verdict")) {
    Table v{"The barrier: its verdict and what holds it", {"", ""}, {}};
    v.rows.push_back({"verdict", "<b>" + escape(s["verdict"].get<std::string>()) + "</b>"});
    v.rows.push_back({"equivalent vertical conductivity at the end",
                      fixed(1e9 * num(s, "equivalent_conductivity_final_m_per_s"), 3) +
                          " x 1e-9 m/s (threshold " +
                          fixed(1e9 * num(s, "tightness_threshold_m_per_s"), 1) + " x 1e-9)"});
    v.rows.push_back({"margin (threshold / k_eq)", fixed(num(s, "tightness_margin"), 2)});
    v.rows.push_back(
        {"the seal: intact clay along the path of least intact clay",
         cm(s, "seal_ligament_m") + " (" + fixed(num(s, "seal_ligament_grains"), 1) + " grains)"});
    const double wo = num(s, "k_eq_without_ligament_m_per_s");
    if (std::isfinite(wo))
      v.rows.push_back({"k_eq were the seal cracked",
                        fixed(wo / num(s, "tightness_threshold_m_per_s"), 2) + " x the threshold"});
    v.rows.push_back({"stops sealing at", cm(s, "tightness_lost_displacement_m")});
    out.push_back(v);
  }
  return out;
}

// A lab series' macro parameters.
std::vector<Table> lab_tables(const json& s) {
  Table t{"Macro parameters of the sample", {"parameter", "value"}, {}};
  for (const char* k : {"young_modulus_MPa", "poisson_ratio", "peak_stress_kPa", "strain_at_peak",
                        "tensile_strength_kPa", "brazilian_tensile_strength_kPa",
                        "friction_angle_deg", "cohesion_kPa"})
    if (s.contains(k) && s[k].is_primitive()) t.rows.push_back({k, escape(s[k].dump())});
  if (t.rows.empty()) return {};
  return {t};
}

Table scalars(const json& s) {
  Table t{"Every figure of summary.json (nested ones there)", {"key", "value"}, {}};
  for (auto it = s.begin(); it != s.end(); ++it)
    if (it.value().is_primitive()) t.rows.push_back({escape(it.key()), escape(it.value().dump())});
  return t;
}

}  // namespace

std::string scenario_as_run(const std::string& file, const std::string& source_text,
                            const std::vector<std::string>& overrides) {
  std::ostringstream o;
  o << "# the scenario as run: " << file << "\n";
  if (overrides.empty()) o << "# no overrides\n";
  for (const auto& v : overrides) o << "# override: " << v << "\n";
  if (source_text.empty())
    o << "# (no scenario text: the scenario was built in memory, e.g. by claydem.build_cover in "
         "Python; summary.json records its cover)\n";
  o << source_text;
  if (!source_text.empty() && source_text.back() != '\n') o << "\n";
  return o.str();
}

std::string scenario_text_as_run(const std::string& as_run) {
  size_t at = 0;
  bool first = true;
  while (at < as_run.size()) {
    const size_t end = as_run.find('\n', at);
    const std::string line = as_run.substr(at, end == std::string::npos ? end : end - at);
    const bool header = first ? line.rfind("# the scenario as run: ", 0) == 0
                              : line == "# no overrides" || line.rfind("# override: ", 0) == 0;
    if (!header) break;
    first = false;
    at = end == std::string::npos ? as_run.size() : end + 1;
  }
  return as_run.substr(at);
}

int write_report_html(const std::string& folder, const json& summary, const std::string& heading,
                      bool nested_pictures) {
  const fs::path dir(folder);
  // every picture: the folder's own first, then its sub-folders', each in name order
  std::vector<std::string> top, nested, reports;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).generic_string();
    const bool own = rel.find('/') == std::string::npos;
    if (e.path().extension() == ".png" && (own || nested_pictures))
      (own ? top : nested).push_back(rel);
    if (!own && !nested_pictures && e.path().filename() == "report.html") reports.push_back(rel);
  }
  std::sort(top.begin(), top.end());
  std::sort(nested.begin(), nested.end());
  std::sort(reports.begin(), reports.end());
  const std::string title = !heading.empty() ? heading
                            : summary.contains("title") && summary["title"].is_string() &&
                                    !summary["title"].get<std::string>().empty()
                                ? summary["title"].get<std::string>()
                                : summary.value("scenario", std::string("claydem results"));
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>claydem: "
    << escape(title) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;max-width:1700px;margin:1em auto;padding:0 1em;color:#222}\n"
    << "table{border-collapse:collapse;margin:0.6em 0 1.4em}\n"
    << "td,th{border:1px solid #bbb;padding:0.25em 0.6em;text-align:left;vertical-align:top}\n"
    << "caption{text-align:left;font-weight:bold;padding:0.3em 0}\n"
    << "th{background:#eee}\nfigure{margin:1em 0}\nimg{max-width:100%;border:1px solid #ddd}\n"
    << ".gallery img{max-width:48%}\npre{background:#f6f6f6;padding:0.8em;overflow-x:auto}\n"
    << "#check{color:#666;font-size:small}\n</style>\n</head>\n<body>\n<h1>" << escape(title)
    << "</h1>\n<p id=\"check\">checking the pictures</p>\n";
  // inputs
  {
    Table t{"Inputs", {"", ""}, {}};
    auto row = [&](const char* what, const char* key) {
      if (summary.contains(key) && !summary[key].is_null())
        t.rows.push_back({what, escape(summary[key].is_string() ? summary[key].get<std::string>()
                                                                : summary[key].dump())});
    };
    row("scenario", "scenario");
    row("seed", "seed");
    if (summary.contains("overrides") && summary["overrides"].is_array()) {
      std::string ov;
      for (const auto& v : summary["overrides"])
        ov += (ov.empty() ? "" : "<br>") + escape(v.is_string() ? v.get<std::string>() : v.dump());
      t.rows.push_back({"overrides", ov.empty() ? "none" : ov});
    }
    row("claydem version", "claydem_version");
    row("threads", "threads");
    row("wall time (s)", "wall_time_s");
    if (!t.rows.empty()) put(o, t);
  }
  // what the run warns of (a movement that is not quasi-static, ...), before any figure
  if (summary.contains("warnings") && summary["warnings"].is_array() &&
      !summary["warnings"].empty()) {
    o << "<h2>Warnings</h2>\n<ul class=\"warnings\">\n";
    for (const auto& w : summary["warnings"])
      o << "<li>" << escape(w.is_string() ? w.get<std::string>() : w.dump()) << "</li>\n";
    o << "</ul>\n";
  }
  std::vector<Table> tables;
  if (summary.contains("reference") && summary["reference"].is_object())
    tables = cover_tables(summary);
  if (summary.contains("tests")) tables = lab_tables(summary);
  for (const auto& t : tables) put(o, t);
  const std::string text = slurp(dir / "report.txt");
  if (!text.empty()) o << "<h2>Report</h2>\n<pre>" << escape(text) << "</pre>\n";
  auto figures = [&](const std::vector<std::string>& files) {
    for (const auto& f : files)
      o << "<figure><img src=\"" << escape(f) << "\" alt=\"" << escape(f) << "\"><figcaption>"
        << escape(f) << "</figcaption></figure>\n";
  };
  if (!top.empty()) {
    o << "<h2>Pictures</h2>\n";
    figures(top);
  }
  if (!nested.empty()) {
    o << "<h2>Pictures in the sub-folders</h2>\n<div class=\"gallery\">\n";
    figures(nested);
    o << "</div>\n";
  }
  if (!reports.empty()) {
    o << "<h2>The runs' reports</h2>\n<ul>\n";
    for (const auto& r : reports)
      o << "<li><a href=\"" << escape(r) << "\">" << escape(r) << "</a></li>\n";
    o << "</ul>\n";
  }
  o << "<h2>Summary</h2>\n";
  put(o, scalars(summary));
  const std::string scenario = slurp(dir / "scenario.toml");
  if (!scenario.empty())
    o << "<h2>The scenario as run</h2>\n<pre>" << escape(scenario) << "</pre>\n";
  o << "<script>\n"
    << "var scriptErrors = 0;\n"
    << "window.addEventListener('error', function (e) {\n"
    << "  if (!(e.target && e.target.tagName === 'IMG')) scriptErrors++;\n"
    << "}, true);\n"
    << "window.addEventListener('load', function () {\n"
    << "  var ok = 0, missing = [];\n"
    << "  for (var i = 0; i < document.images.length; i++) {\n"
    << "    var im = document.images[i];\n"
    << "    if (im.complete && im.naturalWidth > 0) ok++; else "
       "missing.push(im.getAttribute('src'));\n"
    << "  }\n"
    << "  document.getElementById('check').textContent = 'pictures drawn: ' + ok + ' of ' +\n"
    << "    document.images.length + (missing.length ? '; missing: ' + missing.join(', ') : '') +\n"
    << "    '; script errors: ' + scriptErrors;\n"
    << "});\n</script>\n</body>\n</html>\n";
  io::write_file_atomic((dir / "report.html").string(), o.str());
  return static_cast<int>(top.size() + nested.size());
}

}  // namespace claydem::report
