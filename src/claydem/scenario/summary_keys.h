// claydem::scenario summary keys -- the top-level keys of the summary.json a stage scenario's
// run writes (run/run_summary, and for a cap cover field/cap_cover and field/barrier_outputs),
// so that a study's outputs and a back-analysis' targets, which name one of them (the first
// part of a dotted path), are checked before any run. `claydem keys --summary SCENARIO`
// prints them; the end-to-end tests compare them with the runs' own summaries.
#pragma once
#include <string>
#include <vector>

#include "claydem/scenario/scenario.h"

namespace claydem::scenario {

enum class SummaryValue : char {
  kNumber,     // a number (or null where the run had none: no crack, say)
  kText,       // a string
  kContainer,  // an object or an array: a dotted path goes into it
};
struct SummaryKey {
  std::string name;
  SummaryValue value;
};

// The run's keys, then the cap cover's.
std::vector<SummaryKey> summary_keys(const Scenario& sc);
// The names alone.
std::vector<std::string> summary_key_names(const Scenario& sc);

}  // namespace claydem::scenario
