// claydem check FILE: validates a scenario, a study or a calibration file whole (the kind
// read from its sections: [study], [calibration] / [[target]], else a scenario), and says
// what it holds. Throws scenario::InputError on bad input, as the run would.
#pragma once
#include <string>
#include <vector>

namespace claydem::app {

void check_file(const std::string& path, const std::vector<std::string>& sets);

// claydem keys --summary SCENARIO: the summary.json keys its runs write, one a line with
// what each holds (number, text, or an object or array a dotted path goes into).
void print_summary_keys(const std::string& scenario, const std::vector<std::string>& sets);

}  // namespace claydem::app
