// claydem::io::nearest_names -- "did you mean": the known names closest to a misspelt one,
// by edit distance (Levenshtein: insertions, deletions and substitutions of one character),
// for the readers' messages on an unknown or missing key.
#pragma once
#include <algorithm>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace claydem::io {

// The number of one-character edits that turn a into b.
inline size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// Up to `most` of `names` within a quarter of the longer name's length (at least 2 edits)
// of `name`, closest first (ties in the order given).
inline std::vector<std::string> nearest_names(std::string_view name,
                                              const std::vector<std::string>& names,
                                              size_t most = 3) {
  std::vector<std::pair<size_t, size_t>> d;  // (distance, index)
  for (size_t k = 0; k < names.size(); ++k) {
    const size_t e = edit_distance(name, names[k]);
    const size_t limit = std::max<size_t>(2, std::max(name.size(), names[k].size()) / 4);
    if (e > 0 && e <= limit) d.emplace_back(e, k);
  }
  std::stable_sort(d.begin(), d.end(),
                   [](const auto& p, const auto& q) { return p.first < q.first; });
  std::vector<std::string> out;
  for (size_t k = 0; k < d.size() && k < most; ++k) out.push_back(names[d[k].second]);
  return out;
}

// "'a'", "'a' or 'b'", "'a', 'b' or 'c'"
inline std::string quoted_choices(const std::vector<std::string>& names) {
  std::string s;
  for (size_t k = 0; k < names.size(); ++k)
    s += (k == 0 ? "" : k + 1 == names.size() ? " or " : ", ") + ("'" + names[k] + "'");
  return s;
}

}  // namespace claydem::io
