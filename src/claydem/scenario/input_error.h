// claydem::scenario::InputError -- bad input: a scenario, targets or checkpoint file, or an
// override, that cannot be run. The message names the file, the line, the key, the value and
// the allowed range; the command exits with status 2 on it.
#pragma once
#include <stdexcept>

namespace claydem::scenario {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace claydem::scenario
