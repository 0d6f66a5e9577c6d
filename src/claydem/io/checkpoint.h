// claydem::io checkpoint files -- the container of a saved run (run/run_checkpoint.h says
// what goes in it: the scenario text, the run's progress, the model state, the analyses).
//
// Layout: the 20-byte magic "CLAYDEM CHECKPOINT\n\0", the format version (uint32), a
// byte-order mark (uint32 0x01020304), the payload size (uint64), the FNV-1a 64 hash of
// the payload (uint64), then the payload. A file is written to "<path>.tmp" and renamed,
// so a checkpoint on disk is always whole. Reading refuses, with a message naming the
// file and what is wrong: a file that is not a checkpoint, another format version, another
// byte order, a size that does not match (truncated or extended), a hash that does not
// match (corrupted).
#pragma once
#include <cstdint>
#include <string>

#include "claydem/scenario/input_error.h"

namespace claydem::io {

// Version 3 adds the extended pair laws (contact/extended_law.h) and the contacts' rows
// of extended state to the model state; version 4 writes each law term's state as the
// term declares it (contact/law_term.h), a double a field; version 5 the applied forces
// and their work; version 6 the bond softening term; version 7 the local damping's running
// means (step::Settings::damping_mean_time) and the bond confinement term; version 8 the water
// loading's reference for its seepage pressure and the depths its faces in water reached.
// Older files are refused with that message.
constexpr uint32_t kCheckpointVersion = 8;
constexpr uint32_t kCheckpointOldestVersion = 8;

class CheckpointError : public scenario::InputError {
 public:
  using scenario::InputError::InputError;
};

uint64_t fnv1a64(const char* data, size_t size);

// Writes atomically; throws std::runtime_error on an I/O error (a full disk included).
void write_checkpoint(const std::string& path, const std::string& payload);
// The verified payload; throws CheckpointError.
std::string read_checkpoint(const std::string& path, uint32_t* version = nullptr);

}  // namespace claydem::io
