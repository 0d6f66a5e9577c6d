#include "claydem/io/output_dir.h"

#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>

namespace claydem::io {

namespace fs = std::filesystem;

OutputDir::OutputDir(const std::string& target) : target_(fs::absolute(target)) {
  // "<target>.partial-<pid>", or "-2", "-3" ... after it when that exists (a process with
  // the same pid before, e.g. a resumed run in a container): an existing folder, which
  // may hold the checkpoint being resumed, is never touched.
  const std::string base = target_.string() + ".partial-" + std::to_string(::getpid());
  staging_ = base;
  for (int k = 2; fs::exists(staging_); ++k) staging_ = base + "-" + std::to_string(k);
  std::error_code ec;
  fs::create_directories(staging_, ec);
  if (ec) throw std::runtime_error("cannot create " + staging_.string() + ": " + ec.message());
}

OutputDir::~OutputDir() = default;

void OutputDir::commit() {
  std::error_code ec;
  fs::path old;
  if (fs::exists(target_)) {
    old = target_;
    old += ".old-" + std::to_string(::getpid());
    fs::rename(target_, old, ec);
    if (ec) throw std::runtime_error("cannot replace " + target_.string() + ": " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) throw std::runtime_error("cannot rename " + staging_.string() + ": " + ec.message());
  if (!old.empty()) fs::remove_all(old, ec);
  committed_ = true;
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error("cannot write " + path + " (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

std::string default_results_folder(const std::string& stem, const std::vector<std::string>& sets,
                                   const std::optional<uint64_t>& seed) {
  auto safe = [](const std::string& t) {
    std::string o;
    for (char c : t)
      o +=
          std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' ? c : '_';
    return o;
  };
  std::string name = stem;
  for (const auto& s : sets) {
    const size_t eq = s.find('=');
    name += '_';  // (appended apart: GCC 12 warns falsely on "_" + a temporary)
    name += safe(eq == std::string::npos ? s : s.substr(0, eq) + "-" + s.substr(eq + 1));
  }
  if (seed) name += "_seed-" + std::to_string(*seed);
  if (name.size() > 120) {
    uint64_t h = 1469598103934665603ull;  // FNV-1a of the whole name
    for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
    char tail[24];
    std::snprintf(tail, sizeof tail, "_%016llx", static_cast<unsigned long long>(h));
    name = name.substr(0, 100) + tail;
  }
  return (std::filesystem::path("results") / name).string();
}

std::string earlier_results(const std::string& folder) {
  std::ifstream in(std::filesystem::path(folder) / "summary.json");
  if (!in) return {};
  std::string what = "the results of an earlier run";
  try {
    const nlohmann::json s = nlohmann::json::parse(in);
    const std::string file = s.contains("scenario") && s["scenario"].is_string()
                                 ? s["scenario"].get<std::string>()
                             : s.contains("study_file") && s["study_file"].is_string()
                                 ? s["study_file"].get<std::string>()
                                 : "";
    if (!file.empty()) what += " of " + file;
    if (s.contains("seed") && s["seed"].is_number_unsigned())
      what += ", seed " + std::to_string(s["seed"].get<uint64_t>());
    if (s.contains("overrides") && s["overrides"].is_array() && !s["overrides"].empty())
      what += ", with " + std::to_string(s["overrides"].size()) + " override(s)";
  } catch (const std::exception&) {
  }
  return what;
}

}  // namespace claydem::io
