// claydem::io::human -- a number as people read it in messages, progress lines and reports:
// three significant digits.
#pragma once
#include <iomanip>
#include <sstream>
#include <string>

namespace claydem::io {

inline std::string human(double v) {
  std::ostringstream s;
  s << std::setprecision(3) << v;
  return s.str();
}

}  // namespace claydem::io
