// claydem::io::read_study_file -- a design study file (claydem study FILE, docs/study.md)
// to a checked scenario::StudySpec. Every key is checked against the key table (sections
// "study" and "study.axis" of io/keys.cpp) like a scenario's: a bad key or value throws
// scenario::InputError "FILE:LINE: key 'study...' = value: problem; allowed ...". The stage
// scenario it names is then read once per grid point (its axes' values as --set
// overrides), so that a bad address or a value the scenario refuses is reported, naming
// the study file's axis line and the scenario's message, before any run starts. Nothing
// is written.
#pragma once
#include <string>

#include "claydem/scenario/study.h"

namespace claydem::io {

scenario::StudySpec read_study_file(const std::string& path);

}  // namespace claydem::io
