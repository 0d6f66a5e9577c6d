#include "claydem/io/table.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace claydem::io {

bool Table::has(const std::string& name) const {
  for (const auto& n : names)
    if (n == name) return true;
  return false;
}

const std::vector<double>& Table::col(const std::string& name) const {
  for (size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return cols[k];
  throw std::runtime_error((file.empty() ? std::string("table") : file) + ": no column '" + name +
                           "'");
}

const std::vector<std::string>& Table::text_col(const std::string& name) const {
  for (size_t k = 0; k < names.size() && k < text.size(); ++k)
    if (names[k] == name) return text[k];
  throw std::runtime_error((file.empty() ? std::string("table") : file) + ": no column '" + name +
                           "'");
}

void Table::write(const std::string& path) const {
  std::ofstream o(path);
  o << std::setprecision(10);
  for (size_t k = 0; k < names.size(); ++k) o << (k ? "," : "") << names[k];
  o << "\n";
  for (size_t r = 0; r < rows(); ++r) {
    for (size_t k = 0; k < names.size(); ++k) o << (k ? "," : "") << cols[k][r];
    o << "\n";
  }
  o.close();
  if (!o) throw std::runtime_error("cannot write " + path + " (disk full?)");
}

Table read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Table c;
  c.file = path;
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw std::runtime_error(path + ": no header");
  {
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) c.names.push_back(f);
  }
  c.cols.resize(c.names.size());
  c.text.resize(c.names.size());
  c.numeric.assign(c.names.size(), true);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string f;
    for (size_t k = 0; k < c.names.size(); ++k) {
      if (!std::getline(ss, f, ',')) f.clear();
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      const bool number = !f.empty() && *end == '\0';
      c.cols[k].push_back(number ? v : std::nan(""));
      if (!number) c.numeric[k] = false;
      c.text[k].push_back(std::move(f));
    }
  }
  return c;
}

}  // namespace claydem::io
