// What the fuzz targets (tests/fuzz/*_fuzz.cc) share: reading the input as typed values, a
// scratch file for the readers that take a path, and a property check that aborts (libFuzzer
// and the replay tests both treat an abort as a finding).
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>

namespace etde::fuzz {

// A property every input must keep; on violation the input is a finding.
#define ETDE_FUZZ_CHECK(condition)                                                               \
  do {                                                                                           \
    if (!(condition)) {                                                                          \
      std::fprintf(stderr, "%s:%d: fuzz property failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                              \
    }                                                                                            \
  } while (false)

// Consumes the input front to back; past the end every value reads as zero bytes.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  template <typename T>
  T Take() {
    static_assert(std::is_trivially_copyable_v<T>);
    unsigned char raw[sizeof(T)] = {};
    const std::size_t n = std::min(sizeof(T), size_ - pos_);
    if (n > 0) std::memcpy(raw, data_ + pos_, n);
    pos_ += n;
    T value;
    std::memcpy(&value, raw, sizeof(T));
    return value;
  }
  // A value in [0, bound) (bound > 0).
  std::uint32_t Below(std::uint32_t bound) { return Take<std::uint32_t>() % bound; }
  std::size_t left() const { return size_ - pos_; }
  const std::uint8_t* rest() const { return data_ + pos_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

// A directory of this process's own (made once, removed at exit) for inputs read from files.
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("etde-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    static struct Remove {
      std::filesystem::path d;
      ~Remove() {
        std::error_code ec;
        std::filesystem::remove_all(d, ec);
      }
    } remove{d};
    return d;
  }();
  return dir;
}

// Writes the bytes to ScratchDir()/name and returns the path.
inline std::filesystem::path WriteScratch(std::string_view name, const std::uint8_t* data,
                                          std::size_t size) {
  const std::filesystem::path file = ScratchDir() / std::string(name);
  std::FILE* f = std::fopen(file.c_str(), "wb");
  ETDE_FUZZ_CHECK(f != nullptr);
  if (size > 0) ETDE_FUZZ_CHECK(std::fwrite(data, 1, size, f) == size);
  ETDE_FUZZ_CHECK(std::fclose(f) == 0);
  return file;
}

}  // namespace etde::fuzz
