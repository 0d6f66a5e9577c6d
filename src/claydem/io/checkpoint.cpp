#include "claydem/io/checkpoint.h"

#include <cstring>
#include <fstream>
#include <sstream>

#include "claydem/io/output_dir.h"

namespace claydem::io {

namespace {
constexpr char kMagic[20] = "CLAYDEM CHECKPOINT\n";  // + the terminating NUL: 20 bytes
constexpr uint32_t kByteOrder = 0x01020304u;
constexpr size_t kHeader = sizeof(kMagic) + 4 + 4 + 8 + 8;

template <class T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
T get(const std::string& s, size_t at) {
  T v;
  std::memcpy(&v, s.data() + at, sizeof v);
  return v;
}
}  // namespace

uint64_t fnv1a64(const char* data, size_t size) {
  uint64_t h = 1469598103934665603ull;
  for (size_t k = 0; k < size; ++k) {
    h ^= static_cast<unsigned char>(data[k]);
    h *= 1099511628211ull;
  }
  return h;
}

void write_checkpoint(const std::string& path, const std::string& payload) {
  std::string file;
  file.reserve(kHeader + payload.size());
  file.append(kMagic, sizeof kMagic);
  put<uint32_t>(file, kCheckpointVersion);
  put<uint32_t>(file, kByteOrder);
  put<uint64_t>(file, payload.size());
  put<uint64_t>(file, fnv1a64(payload.data(), payload.size()));
  file += payload;
  write_file_atomic(path, file);
}

std::string read_checkpoint(const std::string& path, uint32_t* version_out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(path + ": cannot open the checkpoint file");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  if (s.size() < sizeof kMagic || std::memcmp(s.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(path + ": not a claydem checkpoint (no \"CLAYDEM CHECKPOINT\" header)");
  if (s.size() < kHeader)
    throw CheckpointError(path + ": truncated checkpoint (" + std::to_string(s.size()) +
                          " bytes, shorter than its header)");
  const uint32_t version = get<uint32_t>(s, sizeof kMagic);
  if (version < kCheckpointOldestVersion || version > kCheckpointVersion)
    throw CheckpointError(
        path + ": checkpoint format version " + std::to_string(version) +
        ", this claydem reads versions " + std::to_string(kCheckpointOldestVersion) + " to " +
        std::to_string(kCheckpointVersion) + " only: resume it with the claydem that wrote it");
  if (version_out) *version_out = version;
  if (get<uint32_t>(s, sizeof kMagic + 4) != kByteOrder)
    throw CheckpointError(path + ": checkpoint written on a machine of another byte order");
  const uint64_t size = get<uint64_t>(s, sizeof kMagic + 8);
  const uint64_t hash = get<uint64_t>(s, sizeof kMagic + 16);
  if (s.size() - kHeader != size)
    throw CheckpointError(path + ": " +
                          (s.size() - kHeader < size ? "truncated" : "damaged (extra bytes)") +
                          " checkpoint: " + std::to_string(s.size() - kHeader) +
                          " bytes of data, the header says " + std::to_string(size));
  if (fnv1a64(s.data() + kHeader, size) != hash)
    throw CheckpointError(path + ": corrupted checkpoint (its checksum does not match)");
  return s.substr(kHeader);
}

}  // namespace claydem::io
