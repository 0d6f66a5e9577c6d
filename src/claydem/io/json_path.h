// claydem::io::number_at -- the number at a dotted path of a results JSON (summary.json):
// objects by key, arrays by index ("walls.1.force_N.1"); NaN where there is none. The
// targets of a back-analysis and the outputs of a design study are read with it.
#pragma once
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

namespace claydem::io {

inline double number_at(const nlohmann::json& root, const std::string& path) {
  const nlohmann::json* n = &root;
  for (size_t a = 0; a <= path.size();) {
    const size_t b = std::min(path.find('.', a), path.size());
    const std::string part = path.substr(a, b - a);
    a = b + 1;
    if (n->is_object() && n->contains(part)) {
      n = &(*n)[part];
    } else if (n->is_array() && !part.empty() && part.size() < 10 &&
               part.find_first_not_of("0123456789") == std::string::npos &&
               std::stoull(part) < n->size()) {
      n = &(*n)[std::stoull(part)];
    } else {
      return NAN;
    }
    if (b == path.size()) break;
  }
  return n->is_number() ? n->get<double>() : NAN;
}

}  // namespace claydem::io
