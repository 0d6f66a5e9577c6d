#include "claydem/io/reference_curve.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "claydem/io/number_text.h"
#include "claydem/scenario/input_error.h"

namespace claydem::io {

scenario::ReferenceCurve read_reference_curve(const std::string& path, const std::string& label) {
  scenario::ReferenceCurve c;
  c.label = label;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))  // (not a device or a folder)
    throw scenario::InputError(path + ": no such file (the reference curve)");
  std::ifstream in(path);
  if (!in) throw scenario::InputError(path + ": cannot open the reference curve");
  std::string line;
  int ln = 0;
  bool header = false;
  auto bad = [&](const std::string& msg) {
    throw scenario::InputError(path + ":" + std::to_string(ln) + ": " + msg);
  };
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    if (!header) {  // the column names
      header = true;
      continue;
    }
    std::stringstream ss(line);
    std::string f[2];
    double v[2];
    for (int k = 0; k < 2; ++k) {
      if (!std::getline(ss, f[k], ','))
        bad("expected two numbers, displacement (m) and load (kN/m2): '" + line + "'");
      if (!parse_finite(f[k], v[k]))
        bad(std::string(k == 0 ? "displacement" : "load") + " = '" + f[k] +
            "' is not a finite number");
    }
    if (std::abs(v[0]) > 10.0)
      bad("displacement = " + f[0] + " m out of range; allowed [-10, 10] (metres, not cm?)");
    if (std::abs(v[1]) > 1e6) bad("load = " + f[1] + " kN/m2 out of range; allowed [-1e6, 1e6]");
    c.displacement_m.push_back(v[0]);
    c.load_kPa.push_back(v[1]);
  }
  if (c.displacement_m.size() < 2)
    throw scenario::InputError(path +
                               ": a reference curve needs a header line and at least 2 points, " +
                               "found " + std::to_string(c.displacement_m.size()));
  return c;
}

std::string reference_curve_csv(const scenario::ReferenceCurve& c) {
  std::ostringstream o;
  o.precision(10);
  o << "displacement_m,load_kPa\n";
  for (size_t k = 0; k < c.displacement_m.size(); ++k)
    o << c.displacement_m[k] << "," << c.load_kPa[k] << "\n";
  return o.str();
}

}  // namespace claydem::io
