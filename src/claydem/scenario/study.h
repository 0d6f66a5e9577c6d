// claydem::scenario::StudySpec -- a design study (claydem study FILE, docs/study.md): one stage
// scenario run over the grid of its axes (the product of their values) and over seeds.
// Plain data, every value checked by io::read_study_file: one to three axes, each a --set
// address of the scenario with distinct numbers; distinct seeds; outputs named once; every
// grid point read by the scenario reader without error.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace claydem::scenario {

struct StudyAxisSpec {
  std::string key;                // a --set address of the scenario: stage.lift.max_steps
  std::vector<double> values;     // the grid's values along the axis
  std::vector<std::string> text;  // each value as TOML (an integer stays an integer)
  std::string label;              // the key's shortest tail unique among the axes (names)
  int line = 0;                   // line of the [[study.axis]] table (messages)
};

struct StudySpec {
  std::string file;             // the study file
  std::string scenario;         // the stage scenario (resolved against the study file's folder)
  std::vector<uint64_t> seeds;  // never empty: the file's, or the scenario's own seed
  bool own_seed = false;        // no seeds in the file: the scenario's seed
  std::vector<std::string> outputs;  // summary.json keys (dotted paths) collected per run
  std::vector<std::string> chart;    // outputs drawn in the design charts
  std::vector<StudyAxisSpec> axes;   // one to three
  std::vector<std::string> sets;     // --set KEY=VALUE of every run, before the axes' values

  size_t points() const {
    size_t n = 1;
    for (const auto& a : axes) n *= a.values.size();
    return n;
  }
  size_t runs() const { return points() * seeds.size(); }
  // The value index along each axis of grid point p (axis 0 slowest, the last fastest).
  std::vector<size_t> point(size_t p) const {
    std::vector<size_t> idx(axes.size());
    for (size_t a = axes.size(); a-- > 0;) {
      idx[a] = p % axes[a].values.size();
      p /= axes[a].values.size();
    }
    return idx;
  }
  // The --set KEY=VALUE arguments of a run at grid point p: the study's own, then the axes'.
  std::vector<std::string> run_overrides(size_t p) const {
    std::vector<std::string> out = sets;
    for (auto& o : overrides(p)) out.push_back(std::move(o));
    return out;
  }
  // The axes' --set KEY=VALUE arguments of grid point p (one per axis, in axis order).
  std::vector<std::string> overrides(size_t p) const {
    const std::vector<size_t> idx = point(p);
    std::vector<std::string> out;
    for (size_t a = 0; a < axes.size(); ++a)
      out.push_back(axes[a].key + "=" + axes[a].text[idx[a]]);
    return out;
  }
};

}  // namespace claydem::scenario
