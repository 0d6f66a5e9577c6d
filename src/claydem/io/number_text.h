// claydem::io::human -- a number as people read it in messages, progress lines and reports:
// three significant digits. parse_finite: a CSV field read as a finite number.
#pragma once
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace claydem::io {

inline std::string human(double v) {
  std::ostringstream s;
  s << std::setprecision(3) << v;
  return s.str();
}

// `field` as a finite number, blanks after it allowed; false for anything else.
inline bool parse_finite(const std::string& field, double& v) {
  size_t used = 0;
  try {
    v = std::stod(field, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used > 0 && field.find_first_not_of(" \t", used) == std::string::npos && std::isfinite(v);
}

}  // namespace claydem::io
