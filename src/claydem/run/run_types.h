// claydem::run run types -- what a run is given (RunOptions) and how it ends: a report, an
// interruption with a checkpoint (Interrupted), or a failure it cannot go on from (RunError).
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace claydem::run {

struct RunOptions {
  std::string out_dir = "results/demo";  // resume: empty = the interrupted run's folder
  int threads = 0;                       // 0: OpenMP default
  bool quiet = false;                    // no progress line
  int64_t checkpoint_every = 0;          // steps between checkpoints (0: none by count)
  double checkpoint_minutes = 10.0;      // wall minutes between checkpoints (0: none by time)
  int64_t vtk_every = 0;                 // > 0: a VTK frame (vtk/, *.pvd) every this many steps,
                                         // at the end of each stage and of the run
  int64_t stop_after = 0;                // > 0: checkpoint and stop after this many steps of
                                         // this invocation (a batch slot; continue with resume)
};

// The run stopped before its end (a signal, or stop_after) after writing a checkpoint.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(const std::string& what, int signal) : std::runtime_error(what), signal_(signal) {}
  int signal() const { return signal_; }  // 0: stop_after
 private:
  int signal_;
};

// A run that cannot go on (blow-up): a message naming the step and the likely cause.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunReport {
  double wall_seconds = 0.0;
  int64_t steps = 0;
  std::string summary_path;
  nlohmann::json summary;  // what summary_path holds
};

}  // namespace claydem::run
