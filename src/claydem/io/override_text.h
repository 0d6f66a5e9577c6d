// claydem::io override text -- the --set KEY=VALUE arguments of a stage scenario's
// calibration (calibrate/scenario_calibration.h): a free parameter's value written as the
// shortest text that reads back as the same double, and still a TOML float (1.0, not 1),
// so that the reader that checks the targets file (io/calibration_reader.cpp) and the runs
// of every evaluation read the very same scenario, and best_overrides.txt reproduces it.
#pragma once
#include <charconv>
#include <string>
#include <vector>

#include "claydem/scenario/scenario.h"

namespace claydem::io {

inline std::string override_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";  // (nan, inf: left as they are)
  return s;
}

// The file's fixed sets, then `address=value` of each free parameter at x.
inline std::vector<std::string> calibration_overrides(const scenario::CalibrationSpec& c,
                                                      const std::vector<double>& x) {
  std::vector<std::string> out = c.sets;
  for (size_t k = 0; k < c.free.size() && k < x.size(); ++k)
    out.push_back(c.free[k].parameter + "=" + override_number(x[k]));
  return out;
}

}  // namespace claydem::io
