// claydem::io::OutputDir -- all-or-nothing results folder.
//
// Files are written into a staging folder "<dir>.partial-<pid>" (or "...-<pid>-2" when that
// exists already: an existing folder is never removed) next to the target;
// commit() replaces the target by it with renames, so a reader never sees a half-written
// results folder: either the previous complete one or the new complete one. A run that
// fails leaves at most the staging folder (named as such), never a damaged target.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace claydem::io {

class OutputDir {
 public:
  explicit OutputDir(const std::string& target);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  // Path of a file inside the staging folder.
  std::string path(const std::string& name) const { return (staging_ / name).string(); }
  const std::filesystem::path& target() const { return target_; }
  void commit();

 private:
  std::filesystem::path target_, staging_;
  bool committed_ = false;
};

// The results folder of a run with no --out: results/<stem>, then each override as
// key-value and the seed when one was given (results/cap_cover_seed-2,
// results/demo_simulation.timestep_safety-0.4), so that runs of other inputs never share a
// folder; characters other than letters, digits, '.', '-' and '_' become '_'; a name over
// 120 characters is cut and ends with a hash of the whole.
std::string default_results_folder(const std::string& stem, const std::vector<std::string>& sets,
                                   const std::optional<uint64_t>& seed);

// What `folder` holds of an earlier claydem run ("the results of a run of SCENARIO, seed N"),
// "" when it holds no summary.json.
std::string earlier_results(const std::string& folder);

// Writes `text` to `path` through "<path>.tmp" and a rename; throws on any I/O error
// (a full disk included), never leaving a truncated file under the final name.
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace claydem::io
