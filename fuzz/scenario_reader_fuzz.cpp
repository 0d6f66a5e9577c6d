// libFuzzer target on the scenario reader (bash scripts/fuzz.sh [SECONDS]).
//
// Any bytes go in. The reader must either return a Scenario or throw scenario::InputError
// (bad input: exit status 2 in the program); anything else -- another exception, a crash,
// a sanitizer report (address, undefined behaviour, leak), a hang or an allocation beyond
// the fuzzer's memory limit -- is a bug that libFuzzer reports with the input that causes it.
// CSV files named by [[particles_csv]] are looked up in a folder that does not exist, so
// the fuzzer exercises the TOML side and the "cannot open" path.
#include <cstddef>
#include <cstdint>
#include <string>

#include "claydem/io/scenario_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const claydem::scenario::Scenario sc =
        claydem::io::read_scenario_text(text, "fuzz.toml", "/nonexistent-claydem-fuzz");
    (void)sc;
  } catch (const claydem::scenario::InputError&) {
  }
  return 0;
}
