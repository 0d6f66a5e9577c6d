// claydem::io::Table -- named columns of numbers, the one table type of the results CSV
// files: a lab test records its curve into one and writes it (history.csv), `claydem plot`,
// the figures and the Python module's read_csv read results back into one (history.csv, a
// lab test's history.csv, load_curve.csv).
#pragma once
#include <initializer_list>
#include <string>
#include <vector>

namespace claydem::io {

struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;  // NaN where a field read is not a number
  // Read from a file: the fields as written, and whether every field of the column is a
  // number (a column of words, such as history.csv's stage, is not).
  std::vector<std::vector<std::string>> text;
  std::vector<bool> numeric;
  std::string file;  // the file read, for messages

  Table() = default;
  explicit Table(std::vector<std::string> n) : names(std::move(n)), cols(names.size()) {}
  void add(std::initializer_list<double> row) {
    size_t k = 0;
    for (double v : row) cols[k++].push_back(v);
  }
  bool has(const std::string& name) const;
  // throws std::runtime_error naming the file and the column when it is absent
  const std::vector<double>& col(const std::string& name) const;
  // the fields of a column as written (a table read from a file), throws like col()
  const std::vector<std::string>& text_col(const std::string& name) const;
  size_t rows() const { return cols.empty() ? 0 : cols[0].size(); }
  // CSV with a header line, 10 significant digits; throws naming the file when it cannot be
  // written (a full disk).
  void write(const std::string& path) const;
};

// A column times f (units: kPa to Pa, strain to per cent).
inline std::vector<double> scaled(const std::vector<double>& v, double f) {
  std::vector<double> out(v.size());
  for (size_t k = 0; k < v.size(); ++k) out[k] = f * v[k];
  return out;
}

// Throws std::runtime_error when the file cannot be read or has no header.
Table read_csv(const std::string& path);

}  // namespace claydem::io
