// claydem::core::ByteWriter / ByteReader -- flat binary serialisation of the model state
// (checkpoints, io/checkpoint.h).
//
// Values are stored as their bytes (little-endian x86-64 / aarch64: the checkpoint header
// records the byte order and the sizes, and a reader refuses another), vectors and strings
// with a 64-bit length first. Doubles keep every bit, so a state written and read back is
// bitwise the same. A reader that runs past the end, or meets a length larger than what
// is left, throws TruncatedError: a damaged buffer is refused, never read as garbage.
#pragma once
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace claydem::core {

class TruncatedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ByteWriter {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if constexpr (std::is_same_v<T, bool>) {
      buf_.push_back(v ? 1 : 0);
      return;
    }
    const auto* b = reinterpret_cast<const char*>(&v);
    buf_.append(b, sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    pod<uint64_t>(v.size());
    if (!v.empty()) buf_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod<uint64_t>(s.size());
    buf_.append(s);
  }
  // A section marker: a reader checks it (catches a format mix-up early, with its name).
  void tag(const char* name) { str(name); }
  const std::string& bytes() const { return buf_; }
  std::string take() { return std::move(buf_); }

 private:
  std::string buf_;
};

class ByteReader {
 public:
  ByteReader(const char* data, size_t size) : p_(data), end_(data + size) {}
  explicit ByteReader(const std::string& s) : ByteReader(s.data(), s.size()) {}

  template <class T>
  T pod() {
    static_assert(std::is_trivially_copyable_v<T>);
    if constexpr (std::is_same_v<T, bool>) {  // any byte is read as a valid bool
      need(1);
      return *p_++ != 0;
    }
    need(sizeof(T));
    T v;
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  template <class T>
  void pod(T& v) {
    v = pod<T>();
  }
  template <class T>
  void vec(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const uint64_t n = pod<uint64_t>();
    if (n > static_cast<uint64_t>(end_ - p_) / sizeof(T))
      throw TruncatedError("an array of " + std::to_string(n) + " elements runs past the end");
    v.resize(n);
    if (n) std::memcpy(v.data(), p_, n * sizeof(T));
    p_ += n * sizeof(T);
  }
  std::string str() {
    const uint64_t n = pod<uint64_t>();
    need(n);
    std::string s(p_, n);
    p_ += n;
    return s;
  }
  void str(std::string& s) { s = str(); }
  void tag(const char* name) {
    const std::string got = str();
    if (got != name)
      throw TruncatedError(std::string("section \"") + name + "\" expected, \"" +
                           got.substr(0, 40) + "\" found");
  }
  bool done() const { return p_ == end_; }

 private:
  void need(uint64_t n) const {
    if (n > static_cast<uint64_t>(end_ - p_))
      throw TruncatedError("the data ends before its last record");
  }
  const char* p_;
  const char* end_;
};

}  // namespace claydem::core
